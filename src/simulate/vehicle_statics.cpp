// VehicleBridgeSystem's initial state: the coupled static equilibrium of the beam and the vehicles
// at rest, then the vehicles' speeds (theory.md, "Vehicles on the beam").

#include "vehicle_internal.hpp"

#include <Eigen/QR>

#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace vbi {

using namespace vehicle_detail;

// ---- the initial static equilibrium ---------------------------------------------------------

// Newton on R = [ −K d + G F (beam) ; q̈_i (each static vehicle) ] with the bordered solve
//   Δd = K⁻¹ (R_b + G ΔF),  ΔF = F_q Δq + F_s Δs,  Δs = Σᵀ Δd,   R_v + A_q Δq + A_s Δs = 0,
// reduced to (ΔF, Δq); minimum-norm (complete orthogonal decomposition), because a vehicle
// at rest on free wheels is neutral in x and in the wheels' spin.
struct VehicleBridgeSystem::Statics {
  explicit Statics(VehicleBridgeSystem& system);
  /// The beam's and the static vehicles' residuals at `state` (velocities zero).
  void residual(const Vector& state, Eigen::VectorXd& rb, Eigen::VectorXd& rv) const;
  /// Both residuals as forces relative to the load on the road.
  [[nodiscard]] double merit(const Eigen::VectorXd& rb, const Eigen::VectorXd& rv) const;
  /// Newton from y: the beam's step dd and the unknowns u = [ΔF (2W); Δq (nq)]; leaves the
  /// residuals at y in rb, rv.
  void direction(const Vector& y, Eigen::VectorXd& rb, Eigen::VectorXd& rv, Eigen::VectorXd& dd,
                 Eigen::VectorXd& u) const;
  /// Backtracking along (dd, u): the wheels stay in contact and the merit decreases. Moves y and
  /// returns true when it found such a step, with its merit in `m0`.
  bool line_search(Vector& y, const Eigen::VectorXd& dd, const Eigen::VectorXd& u, double& m0) const;

  VehicleBridgeSystem& sys;
  Eigen::Index W = 0;   // wheels
  Eigen::Index nq = 0;  // independent coordinates of the vehicles that start static
  double weight = 0.0;
  // The vehicles' residual is judged as a force: the acceleration of each independent
  // coordinate times its mass (or inertia), relative to the load on the road. (A light wheel on
  // a stiff contact has accelerations at the rounding level of k ulp(y) / m; its force does not.)
  Eigen::VectorXd coordinate_mass;

 private:
  /// The Jacobian blocks at y: the contact forces per state (Fq) and per surface value (Fs),
  /// the static vehicles' accelerations per state (Aq) and per surface value (As); `on`: the
  /// wheels on the beam, `shapes`: their shape functions at y.
  void jacobian_blocks(const Vector& y, Eigen::MatrixXd& Fq, Eigen::MatrixXd& Fs, Eigen::MatrixXd& Aq,
                       Eigen::MatrixXd& As, std::vector<bool>& on, std::vector<BeamDynamics::Shape>& shapes) const;
  /// The beam: H = K⁻¹ G, Δd0 = K⁻¹ R_b, and the surface values (w, ∂w/∂x) of both (P, s0).
  void beam_response(const Eigen::VectorXd& rb, const std::vector<BeamDynamics::Shape>& shapes,
                     const std::vector<bool>& on, Eigen::MatrixXd& H, Eigen::MatrixXd& P, Eigen::VectorXd& dd0,
                     Eigen::VectorXd& s0) const;
};

VehicleBridgeSystem::Statics::Statics(VehicleBridgeSystem& system)
    : sys(system), W(static_cast<Eigen::Index>(system.wheel_count_)), weight(total_weight(system.spec_)) {
  for (const auto& v : sys.vehicles_) nq += v->static_start ? v->ni : 0;
  coordinate_mass.resize(nq);
  Eigen::Index r = 0;
  for (const auto& v : sys.vehicles_) {
    if (!v->static_start) continue;
    const Eigen::VectorXd masses = mbd::mass_diagonal(v->model);
    coordinate_mass.segment(r, v->ni) = mbd::gather(masses, v->dynamics->partition().independent);
    r += v->ni;
  }
}

void VehicleBridgeSystem::Statics::residual(const Vector& state, Eigen::VectorXd& rb, Eigen::VectorXd& rv) const {
  Vector& ydot = sys.work_rates_[3];
  ydot.resize(sys.size_);
  sys.evaluate(0.0, state, &ydot);
  rb.resize(sys.n_);
  if (sys.beam_) {
    sys.beam_->internal_force(state.head(sys.n_), Eigen::VectorXd::Zero(sys.n_), rb);
    for (const auto& v : sys.vehicles_) {
      for (std::size_t i = 0; i < v->wheels.size(); ++i) {
        const WheelContact& c = v->contact[i];
        if (c.on_beam) BeamDynamics::add_point_load(sys.shapes_[v->first_wheel + i], -c.tangential_N, -c.normal_N, rb);
      }
    }
  }
  rv.resize(nq);
  Eigen::Index r = 0;
  for (const auto& v : sys.vehicles_) {
    if (!v->static_start) continue;
    rv.segment(r, v->ni) = ydot.segment(v->offset + v->ni, v->ni);
    r += v->ni;
  }
}

double VehicleBridgeSystem::Statics::merit(const Eigen::VectorXd& rb, const Eigen::VectorXd& rv) const {
  return (rb.size() ? rb.lpNorm<Eigen::Infinity>() / weight : 0.0) +
         (rv.size() ? rv.cwiseProduct(coordinate_mass).lpNorm<Eigen::Infinity>() / weight : 0.0);
}

void VehicleBridgeSystem::Statics::jacobian_blocks(const Vector& y, Eigen::MatrixXd& Fq, Eigen::MatrixXd& Fs,
                                                   Eigen::MatrixXd& Aq, Eigen::MatrixXd& As, std::vector<bool>& on,
                                                   std::vector<BeamDynamics::Shape>& shapes) const {
  // (velocities zero: the rate columns are unused)
  Vector& ydot = sys.work_rates_[4];
  ydot.resize(sys.size_);
  sys.evaluate(0.0, y, &ydot);
  shapes = sys.shapes_;
  Fq = Eigen::MatrixXd::Zero(2 * W, nq);
  Fs = Eigen::MatrixXd::Zero(2 * W, 2 * W);
  Aq = Eigen::MatrixXd::Zero(nq, nq);
  As = Eigen::MatrixXd::Zero(nq, 2 * W);
  on.assign(sys.wheel_count_, false);
  Eigen::MatrixXd a, bs, cz, ds;
  Eigen::Index qo = 0;
  for (const auto& vp : sys.vehicles_) {
    Vehicle& v = *vp;
    const auto wo = static_cast<Eigen::Index>(v.first_wheel), nwv = static_cast<Eigen::Index>(v.wheels.size());
    for (std::size_t i = 0; i < v.wheels.size(); ++i) on[v.first_wheel + i] = sys.beam_ && v.contact[i].on_beam;
    sys.vehicle_jacobian(v, 0.0, y.segment(v.offset, 2 * v.ni), ydot.segment(v.offset, 2 * v.ni), a, bs, cz, ds);
    for (Eigen::Index i = 0; i < nwv; ++i) {
      for (int k = 0; k < 2; ++k) Fs.col(2 * (wo + i) + k).segment(2 * wo, 2 * nwv) = ds.col(4 * i + k);
    }
    if (!v.static_start) continue;
    Fq.block(2 * wo, qo, 2 * nwv, v.ni) = cz.leftCols(v.ni);
    Aq.block(qo, qo, v.ni, v.ni) = a.bottomLeftCorner(v.ni, v.ni);
    for (Eigen::Index i = 0; i < nwv; ++i) {
      for (int k = 0; k < 2; ++k) As.col(2 * (wo + i) + k).segment(qo, v.ni) = bs.col(4 * i + k).tail(v.ni);
    }
    qo += v.ni;
  }
}

void VehicleBridgeSystem::Statics::beam_response(const Eigen::VectorXd& rb, const std::vector<BeamDynamics::Shape>& shapes,
                                                 const std::vector<bool>& on, Eigen::MatrixXd& H, Eigen::MatrixXd& P,
                                                 Eigen::VectorXd& dd0, Eigen::VectorXd& s0) const {
  const int n = sys.n_;
  H = Eigen::MatrixXd::Zero(n, 2 * W);
  P = Eigen::MatrixXd::Zero(2 * W, 2 * W);
  dd0 = Eigen::VectorXd::Zero(n);
  s0 = Eigen::VectorXd::Zero(2 * W);
  if (!sys.beam_) return;
  dd0 = sys.beam_->solve_stiffness(rb);
  Eigen::VectorXd load(n);
  for (std::size_t j = 0; j < sys.wheel_count_; ++j) {
    if (!on[j]) continue;
    for (int k = 0; k < 2; ++k) {
      load.setZero();
      BeamDynamics::add_point_load(shapes[j], k == 1 ? -1.0 : 0.0, k == 0 ? -1.0 : 0.0, load);
      H.col(2 * static_cast<Eigen::Index>(j) + k) = sys.beam_->solve_stiffness(load);
    }
  }
  for (std::size_t j = 0; j < sys.wheel_count_; ++j) {
    if (!on[j]) continue;
    const BeamDynamics::Shape& s = shapes[j];
    const auto r = 2 * static_cast<Eigen::Index>(j);
    s0(r) = s.w_of(dd0);
    s0(r + 1) = s.dot(s.dw, s.mdw, dd0);
    for (Eigen::Index c = 0; c < 2 * W; ++c) {
      P(r, c) = s.w_of(H.col(c));
      P(r + 1, c) = s.dot(s.dw, s.mdw, H.col(c));
    }
  }
}

void VehicleBridgeSystem::Statics::direction(const Vector& y, Eigen::VectorXd& rb, Eigen::VectorXd& rv,
                                             Eigen::VectorXd& dd, Eigen::VectorXd& u) const {
  Eigen::MatrixXd Fq, Fs, Aq, As;
  std::vector<bool> on;
  std::vector<BeamDynamics::Shape> shapes;
  jacobian_blocks(y, Fq, Fs, Aq, As, on, shapes);
  residual(y, rb, rv);
  Eigen::MatrixXd H, P;
  Eigen::VectorXd dd0, s0;
  beam_response(rb, shapes, on, H, P, dd0, s0);
  Eigen::MatrixXd m(2 * W + nq, 2 * W + nq);
  m.topLeftCorner(2 * W, 2 * W) = Eigen::MatrixXd::Identity(2 * W, 2 * W) - Fs * P;
  m.topRightCorner(2 * W, nq) = -Fq;
  m.bottomLeftCorner(nq, 2 * W) = As * P;
  m.bottomRightCorner(nq, nq) = Aq;
  Eigen::VectorXd rhs(2 * W + nq);
  rhs.head(2 * W) = Fs * s0;
  rhs.tail(nq) = -rv - As * s0;
  // Newtons and metres differ by ~10⁸ here: solve in units of a wheel load and of the
  // deflection scale, rows in units of a wheel load and of g, so that the rank threshold
  // separates the neutral directions (x, spin) from the stiff ones.
  const double force_unit = weight / static_cast<double>(std::max<Eigen::Index>(W, 1));
  const double length_unit = sys.beam_ ? sys.beam_->deflection_scale_m() : 1e-3;
  Eigen::VectorXd unknown_unit(2 * W + nq), row_unit(2 * W + nq);
  unknown_unit.head(2 * W).setConstant(force_unit);
  unknown_unit.tail(nq).setConstant(length_unit);
  row_unit.head(2 * W).setConstant(1.0 / force_unit);
  row_unit.tail(nq) = coordinate_mass / force_unit;
  const Eigen::MatrixXd scaled = row_unit.asDiagonal() * m * unknown_unit.asDiagonal();
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(scaled);
  cod.setThreshold(1e-9);
  u = unknown_unit.cwiseProduct(cod.solve(row_unit.cwiseProduct(rhs)));
  dd = dd0 + H * u.head(2 * W);
}

bool VehicleBridgeSystem::Statics::line_search(Vector& y, const Eigen::VectorXd& dd, const Eigen::VectorXd& u,
                                               double& m0) const {
  double step = 1.0;
  Vector trial;
  Eigen::VectorXd rb1, rv1;
  double m1 = m0;
  for (int halving = 0; halving < 40; ++halving, step *= 0.5) {
    trial = y;
    if (sys.beam_) trial.head(sys.n_) += step * dd;
    Eigen::Index qo = 0;
    for (const auto& v : sys.vehicles_) {
      if (!v->static_start) continue;
      trial.segment(v->offset, v->ni) += step * u.segment(2 * W + qo, v->ni);
      qo += v->ni;
    }
    residual(trial, rb1, rv1);
    bool touching = true;
    for (const auto& v : sys.vehicles_) {
      for (const WheelContact& c : v->contact) touching &= !v->static_start || c.overlap_m > 0.0;
    }
    m1 = merit(rb1, rv1);
    if (touching && m1 < m0) break;
  }
  if (!(m1 < m0)) return false;  // at the rounding floor
  y = trial;
  m0 = m1;
  return true;
}

void VehicleBridgeSystem::lower_onto_road(Vector& y) {
  // Start from touching wheels: lower a vehicle whose wheels do not overlap the road by the
  // overlap of an even share of its weight.
  ensure(0.0, y);
  for (auto& vp : vehicles_) {
    Vehicle& v = *vp;
    if (!v.static_start) continue;
    double lowest = std::numeric_limits<double>::infinity();
    const double weight = vehicle_load_N(v.model);
    for (const WheelContact& c : v.contact) lowest = std::min(lowest, c.overlap_m);
    const double want = static_overlap_m(v.wheels.front(), weight / static_cast<double>(v.wheels.size()));
    if (lowest < want) {
      const double drop = want - lowest;
      mbd::State s{v.dynamics->q(), Eigen::VectorXd::Zero(v.dynamics->q().size())};
      for (std::size_t b = 0; b < v.model.bodies.size(); ++b) {
        s.q[mbd::coordinate_index(static_cast<mbd::BodyIndex>(b), mbd::Coordinate::Y)] -= drop;
      }
      v.dynamics->solve_configuration(0.0, mbd::gather(s.q, v.dynamics->partition().independent),
                                      Eigen::VectorXd::Zero(v.ni));
      y.segment(v.offset, v.ni) = mbd::gather(v.dynamics->q(), v.dynamics->partition().independent);
    }
  }
  invalidate_cache();
}

void VehicleBridgeSystem::solve_static_equilibrium(Vector& y) {
  const Statics statics(*this);
  Eigen::VectorXd rb, rv, dd, u;
  statics.residual(y, rb, rv);
  double m0 = statics.merit(rb, rv);
  // Converged at 1e-11 of the load on the road, ~10x the rounding floor of the Hertz contact
  // forces of the Table 3 vehicle (ulp(0.1 m) × 3.5e8 N/m / 11768 N ≈ 4e-13). A stiffer contact
  // has a higher floor: where Newton stops improving, below 1e-8, that floor is accepted.
  const double tolerance = 1e-11, floor_limit = 1e-8;
  int iteration = 0;
  for (; iteration < 60 && m0 > tolerance; ++iteration) {
    statics.direction(y, rb, rv, dd, u);
    if (!statics.line_search(y, dd, u, m0)) break;
  }
  if (!(m0 <= floor_limit)) {
    throw std::runtime_error(fmt::format("static equilibrium of the vehicles at t = 0 not found: residual {:.3e} "
                                         "after {} Newton iterations (are the wheels on the road and the "
                                         "suspension able to carry the weight?)",
                                         m0, iteration));
  }
}

void VehicleBridgeSystem::drive_off(Vector& y) {
  // Every body at the vehicle's speed, rolling wheels spinning at −v/R, locked wheels with
  // their mount; then the velocities are projected onto the constraints.
  for (std::size_t k = 0; k < vehicles_.size(); ++k) {
    Vehicle& v = *vehicles_[k];
    const double speed = spec_.vehicles[k].speed_m_per_s;
    mbd::State s{v.dynamics->q(), Eigen::VectorXd::Zero(v.dynamics->q().size())};
    // Rigid wheels: the stiff static-start spring left an overlap of ~rigid_static_overlap_m;
    // lift the vehicle by the mean of them so that the constraint y − R − w = 0 holds (exactly
    // for one rigid wheel or equal loads; otherwise to their spread, a fraction of 1e-8 m).
    double lift = 0.0;
    int rigid = 0;
    for (std::size_t i = 0; i < v.wheels.size(); ++i) {
      if (!is_rigid(v.wheels[i].law)) continue;
      lift += v.contact[i].overlap_m;
      ++rigid;
    }
    if (rigid > 0) {
      for (std::size_t b = 0; b < v.model.bodies.size(); ++b) {
        s.q[mbd::coordinate_index(static_cast<mbd::BodyIndex>(b), mbd::Coordinate::Y)] += lift / rigid;
      }
    }
    const Eigen::VectorXd given = spec_.vehicles[k].initial.qd;
    for (std::size_t b = 0; b < v.model.bodies.size(); ++b) {
      const auto body = static_cast<mbd::BodyIndex>(b);
      s.qd[mbd::coordinate_index(body, mbd::Coordinate::X)] = speed;
    }
    if (given.size() == s.qd.size()) s.qd += given;
    for (const WheelSpec& w : v.wheels) {
      if (w.traction != WheelTraction::Locked) {
        s.qd[mbd::coordinate_index(w.body, mbd::Coordinate::Phi)] += -speed / w.radius_m;
      } else {
        s.qd[mbd::coordinate_index(w.body, mbd::Coordinate::Phi)] = s.qd[mbd::coordinate_index(w.mount, mbd::Coordinate::Phi)];
      }
    }
    mbd::project_initial_conditions(v.model, 0.0, s, v.newton);
    v.dynamics->solve_configuration(0.0, mbd::gather(s.q, v.dynamics->partition().independent),
                                    mbd::gather(s.qd, v.dynamics->partition().independent));
    y.segment(v.offset, 2 * v.ni) = v.pack();
    v.dynamics->reset_newton_monitor();
  }
}

void VehicleBridgeSystem::solve_static_start() {
  Vector y = Vector::Zero(size_);
  for (const auto& v : vehicles_) y.segment(v->offset, 2 * v->ni) = v->pack();
  for (auto& v : vehicles_) v->dynamics->reset_newton_monitor();
  // Velocities zero while the statics are solved.
  for (const auto& v : vehicles_) y.segment(v->offset + v->ni, v->ni).setZero();

  bool any_static = false;
  for (const auto& v : vehicles_) any_static |= v->static_start;
  // At rest a drive torque has nothing to push against (no slip, no friction): the statics are
  // solved without it; it acts from t = 0.
  static_phase_ = true;
  if (any_static) {
    lower_onto_road(y);
    solve_static_equilibrium(y);
  }

  // The static wheel loads (the moving-load model of the same axles), at rest.
  invalidate_cache();
  ensure(0.0, y);
  static_phase_ = false;
  invalidate_cache();
  const double x_ref = vehicles_.front()->contact.front().x_m;
  for (const auto& v : vehicles_) {
    for (const WheelContact& c : v->contact) static_loads_.push_back({c.x_m - x_ref, c.normal_N});
  }

  drive_off(y);
  // On a profile a rigid wheel may start on a slope: its velocity is made to follow the surface
  // here, whichever way the impulse points (it is the initial condition, not an impact). On a
  // smooth road the first event does the same, and only a tensile impulse there is a lift-off.
  if (road_.has_profile() && !rigid_wheels_.empty()) (void)rigid_impact(0.0, y);
  initial_ = y;
  invalidate_cache();
  set_brackets(0.0, initial_);
  for (const auto& v : vehicles_) {
    for (const WheelContact& c : v->contact) {
      if (c.on_beam) first_on_ = 0.0;
    }
  }
}

}  // namespace vbi
