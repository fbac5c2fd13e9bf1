// VehicleBridgeSystem's Newton solve of (I − γJ) x = b: difference-quotient blocks of each vehicle
// and the beam block, coupled through the contact forces (theory.md, "Vehicles on the beam").

#include "vehicle_internal.hpp"

#include <algorithm>
#include <cstddef>

#include <Eigen/LU>

namespace vbi {

using namespace vehicle_detail;

// ---- Jacobian blocks ------------------------------------------------------------------------

void VehicleBridgeSystem::vehicle_jacobian(Vehicle& v, double t, const ConstVectorRef& z, const ConstVectorRef& zdot,
                                           Eigen::MatrixXd& a, Eigen::MatrixXd& bs, Eigen::MatrixXd& cz,
                                           Eigen::MatrixXd& ds) const {
  // At entry the vehicle's workspace holds the evaluation at (t, z) with its surface values.
  VehicleJacobianScales& scales = newton_->scales;
  scales.on_deck_columns = beam_ != nullptr;
  scales.length_m = beam_ ? beam_->deflection_scale_m() : 1e-3;
  scales.rate_m_per_s = scales.length_m * (beam_ ? beam_->omega1_rad_per_s() : 10.0);
  scales.state = model_->tolerance_scales().segment(v.offset, 2 * v.ni);
  v.jacobian(t, z, zdot, scales, !static_phase_, a, bs, cz, ds);
  invalidate_cache();
}


// The coupled Newton system in the contact-force changes φ (2W) and the vehicle states x_z (Z):
//  [ I − Ds P     −Cz     ] [φ  ]   [ Ds s0          ]
//  [ −γ Bs P     I − γ A  ] [x_z] = [ b_z + γ Bs s0  ]
// A, Bs, Cz and Ds are block diagonal by vehicle (vehicles touch only through the beam, in P).
// Each vehicle's x_z is eliminated with its own L = I − γA:
//   x_z = L⁻¹ (r_z + γ Bs P φ),   (I − G P) φ = Ds s0 + Cz L⁻¹ r_z,   G = Ds + γ Cz L⁻¹ Bs.
// P is zero but in the columns and rows of the wheels on the beam (the active set C: only they
// load it and only their surface moves with it), so x_z and the beam need only φ_C, and
//   (I − (G P)_CC) φ_C = (Ds s0 + Cz L⁻¹ r_z)_C
// is the only coupled factorisation: 2c × 2c for the c wheels on the deck (a train of 8 cars on a
// 20 m deck: about 20 × 20, where the whole system is 2W + Z ≈ 300). A vehicle with no wheel on
// the deck needs only its own L.
void VehicleBridgeSystem::prepare_newton(double t, const ConstVectorRef& y, double gamma, NewtonSetup setup) {
  Newton& nw = *newton_;
  // A Rebuild right after an event's jump takes only the blocks the event made stale (mark_stale_jacobians).
  const bool rebuild = (setup == NewtonSetup::Rebuild && !nw.event_rebuild) || !nw.jacobians_valid ||
                       nw.blocks.size() != vehicles_.size();
  nw.event_rebuild = false;
  nw.gamma = gamma;
  if (beam_) newton_->beam->prepare(gamma);
  // The contact points first (usually a cache hit: the stepper has just evaluated f here). A
  // refactorisation at a new γ on kept vehicle blocks needs only them, for the beam's shape
  // functions under the wheels; the accelerations are evaluated when a block is rebuilt.
  ensure_contacts(t, y);
  Vector& ydot = work_rates_[2];
  bool have_rates = false;
  const auto W = static_cast<Eigen::Index>(wheel_count_);
  // The beam's shape functions at the contact points of this evaluation.
  nw.shapes = shapes_;
  nw.on_beam.assign(wheel_count_, false);
  for (const auto& vp : vehicles_) {
    for (std::size_t i = 0; i < vp->wheels.size(); ++i) nw.on_beam[vp->first_wheel + i] = beam_ && vp->contact[i].on_beam;
  }
  nw.blocks.resize(vehicles_.size());
  for (std::size_t k = 0; k < vehicles_.size(); ++k) {
    Vehicle& v = *vehicles_[k];
    Newton::VehicleBlock& blk = nw.blocks[k];
    const Eigen::Index nz = 2 * v.ni;
    const auto wheels = static_cast<Eigen::Index>(v.wheels.size());
    const auto on_beam = nw.on_beam.begin() + static_cast<std::ptrdiff_t>(v.first_wheel);
    const bool same_contacts = std::equal(blk.on_beam.begin(), blk.on_beam.end(), on_beam, on_beam + wheels);
    if (rebuild || blk.stale || blk.A.rows() != nz || !same_contacts) {
      blk.stale = false;
      blk.z0 = v.offset - 2 * n_;
      blk.nz = nz;
      blk.w0 = static_cast<Eigen::Index>(v.first_wheel);
      blk.nw = wheels;
      blk.on_beam.assign(on_beam, on_beam + wheels);
      if (!have_rates) {
        // (the vehicles' workspaces then hold this evaluation, as vehicle_jacobian expects)
        ydot.resize(size_);
        evaluate(t, y, &ydot);
        have_rates = true;
      }
      vehicle_jacobian(v, t, y.segment(v.offset, nz), ydot.segment(v.offset, nz), blk.A, blk.Bs, blk.Cz, blk.Ds);
    }
    // L = I − γA with A = [0 I; A21 A22] (ż's first half is q̇_i itself: the difference quotients
    // give that block to rounding) reduces to S = I − γ A22 − γ² A21 on the rates, and
    // E = L⁻¹ Bs with Bs = [0; Bs2] (the road changes no q̇_i) to E2 = S⁻¹ Bs2, E1 = γ E2.
    const Eigen::Index ni = nz / 2;
    blk.S = -gamma * blk.A.bottomRightCorner(ni, ni);
    blk.S.noalias() -= (gamma * gamma) * blk.A.bottomLeftCorner(ni, ni);
    blk.S.diagonal().array() += 1.0;
    blk.lu.compute(blk.S);
    blk.on_deck = std::any_of(on_beam, on_beam + wheels, [](bool b) { return b; });  // (false on a rigid bridge)
    if (blk.on_deck) {
      blk.E.resize(nz, 4 * wheels);
      blk.E.bottomRows(ni) = blk.lu.solve(blk.Bs.bottomRows(ni));
      blk.E.topRows(ni) = gamma * blk.E.bottomRows(ni);
      blk.G = blk.Ds + gamma * (blk.Cz * blk.E);
    }
    blk.work.resize(ni);
  }
  nw.jacobians_valid = true;
  // Beam response to each active contact force component and its surface values.
  nw.active.clear();
  for (Newton::VehicleBlock& blk : nw.blocks) {
    blk.a0 = static_cast<Eigen::Index>(nw.active.size());
    for (Eigen::Index j = blk.w0; j < blk.w0 + blk.nw; ++j) {
      if (!nw.on_beam[static_cast<std::size_t>(j)]) continue;
      nw.active.push_back(2 * j);
      nw.active.push_back(2 * j + 1);
    }
    blk.na = static_cast<Eigen::Index>(nw.active.size()) - blk.a0;
  }
  const auto c2 = static_cast<Eigen::Index>(nw.active.size());
  nw.H.setZero(n_, c2);
  nw.P.setZero(4 * W, c2);
  if (beam_ && c2 > 0) {
    Eigen::VectorXd load(n_);
    for (Eigen::Index a = 0; a < c2; ++a) {
      const Eigen::Index col = nw.active[static_cast<std::size_t>(a)];
      const BeamDynamics::Shape& s = nw.shapes[static_cast<std::size_t>(col / 2)];
      load.setZero();
      // Force on the beam per unit contact force: −N downward, −T along.
      BeamDynamics::add_point_load(s, col % 2 == 1 ? -1.0 : 0.0, col % 2 == 0 ? -1.0 : 0.0, load);
      nw.H.col(a) = newton_->beam->load_response(load);
    }
    for (std::size_t j = 0; j < wheel_count_; ++j) {
      if (!nw.on_beam[j]) continue;
      const BeamDynamics::Shape& s = nw.shapes[j];
      const auto r = 4 * static_cast<Eigen::Index>(j);
      for (Eigen::Index a = 0; a < c2; ++a) {
        const auto h = nw.H.col(a);
        nw.P(r, a) = gamma * s.w_of(h);
        nw.P(r + 1, a) = gamma * s.dot(s.dw, s.mdw, h);
        nw.P(r + 2, a) = s.w_of(h);
        nw.P(r + 3, a) = s.u_of(h);
      }
    }
  }
  // I − (G P)_CC: each vehicle on the deck contributes its active rows.
  Eigen::MatrixXd m = Eigen::MatrixXd::Identity(c2, c2);
  for (const Newton::VehicleBlock& blk : nw.blocks) {
    if (!blk.on_deck) continue;
    nw.gp.noalias() = blk.G * nw.P.middleRows(4 * blk.w0, 4 * blk.nw);
    for (Eigen::Index a = blk.a0; a < blk.a0 + blk.na; ++a) {
      m.row(a) -= nw.gp.row(nw.active[static_cast<std::size_t>(a)] - 2 * blk.w0);
    }
  }
  if (c2 > 0) nw.schur.compute(m);
  nw.s0.resize(4 * W);
  nw.rhs.resize(2 * W);
  nw.phi_active.resize(c2);
  nw.surface.resize(4 * W);
  nw.yz.resize(size_ - 2 * n_);
}

void VehicleBridgeSystem::solve_newton(VectorRef b) {
  Newton& nw = *newton_;
  const auto W = static_cast<Eigen::Index>(wheel_count_);
  nw.s0.setZero();
  if (beam_) {
    newton_->beam->solve(b.head(n_), b.segment(n_, n_));
    const auto xd = b.head(n_);
    const auto xv = b.segment(n_, n_);
    for (std::size_t j = 0; j < wheel_count_; ++j) {
      if (!nw.on_beam[j]) continue;
      const BeamDynamics::Shape& s = nw.shapes[j];
      const auto r = 4 * static_cast<Eigen::Index>(j);
      nw.s0(r) = s.w_of(xd);
      nw.s0(r + 1) = s.dot(s.dw, s.mdw, xd);
      nw.s0(r + 2) = s.w_of(xv);
      nw.s0(r + 3) = s.u_of(xv);
    }
  }
  // y_z = L⁻¹ (b_z + γ Bs s0) = L⁻¹ b_z + γ E s0; the Schur right-hand side (Ds s0 + Cz y_z)_C.
  auto bz = b.tail(size_ - 2 * n_);
  const auto c2 = static_cast<Eigen::Index>(nw.active.size());
  for (Newton::VehicleBlock& blk : nw.blocks) {
    auto yz = nw.yz.segment(blk.z0, blk.nz);
    // L⁻¹ b: the rates from S (b2 + γ A21 b1), then the positions b1 + γ (rates).
    const Eigen::Index ni = blk.nz / 2;
    const auto bv = bz.segment(blk.z0, blk.nz);
    blk.work = bv.tail(ni);
    blk.work.noalias() += nw.gamma * (blk.A.bottomLeftCorner(ni, ni) * bv.head(ni));
    yz.tail(ni) = blk.lu.solve(blk.work);
    yz.head(ni) = bv.head(ni) + nw.gamma * yz.tail(ni);
    if (!blk.on_deck) continue;  // (s0 and P are zero in its rows: y_z is its x_z)
    const auto s0 = nw.s0.segment(4 * blk.w0, 4 * blk.nw);
    yz.noalias() += nw.gamma * (blk.E * s0);
    auto r = nw.rhs.segment(2 * blk.w0, 2 * blk.nw);
    r.noalias() = blk.Ds * s0;
    r.noalias() += blk.Cz * yz;
    for (Eigen::Index a = blk.a0; a < blk.a0 + blk.na; ++a) nw.phi_active[a] = nw.rhs[nw.active[static_cast<std::size_t>(a)]];
  }
  if (c2 > 0) nw.phi_active = nw.schur.solve(nw.phi_active);
  // x_z = y_z + γ E (P φ).
  nw.surface.noalias() = nw.P * nw.phi_active;
  for (const Newton::VehicleBlock& blk : nw.blocks) {
    auto xz = bz.segment(blk.z0, blk.nz);
    xz = nw.yz.segment(blk.z0, blk.nz);
    if (blk.on_deck) xz.noalias() += nw.gamma * (blk.E * nw.surface.segment(4 * blk.w0, 4 * blk.nw));
  }
  if (beam_ && W > 0) {
    nw.dv.noalias() = nw.H * nw.phi_active;
    b.segment(n_, n_) += nw.dv;
    b.head(n_) += nw.gamma * nw.dv;
  }
}

}  // namespace vbi
