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

void VehicleBridgeSystem::solve_static_start() {
  Vector y = Vector::Zero(size_);
  for (const auto& v : vehicles_) y.segment(v->offset, 2 * v->ni) = pack(*v);
  for (auto& v : vehicles_) v->dynamics->reset_newton_monitor();
  // Velocities zero while the statics are solved.
  for (const auto& v : vehicles_) y.segment(v->offset + v->ni, v->ni).setZero();

  bool any_static = false;
  for (const auto& v : vehicles_) any_static |= v->static_start;
  // At rest a drive torque has nothing to push against (no slip, no friction): the statics are
  // solved without it; it acts from t = 0.
  static_phase_ = true;
  if (any_static) {
    // Start from touching wheels: lower a vehicle whose wheels do not overlap the road by the
    // overlap of an even share of its weight.
    ensure(0.0, y);
    for (auto& vp : vehicles_) {
      Vehicle& v = *vp;
      if (!v.static_start) continue;
      double lowest = std::numeric_limits<double>::infinity();
      const double weight = vehicle_load(v.model);
      for (const WheelContact& c : v.contact) lowest = std::min(lowest, c.overlap_m);
      const double want = overlap_for(v.wheels.front(), weight / static_cast<double>(v.wheels.size()));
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
    cache_valid_ = false;

    // Newton on R = [ −K d + G F (beam) ; q̈_i (each static vehicle) ] with the bordered solve
    //   Δd = K⁻¹ (R_b + G ΔF),  ΔF = F_q Δq + F_s Δs,  Δs = Σᵀ Δd,   R_v + A_q Δq + A_s Δs = 0,
    // reduced to (ΔF, Δq); minimum-norm (complete orthogonal decomposition), because a vehicle
    // at rest on free wheels is neutral in x and in the wheels' spin.
    const auto W = static_cast<Eigen::Index>(wheel_count_);
    const double weight = total_weight(spec_);
    Eigen::Index nq = 0;
    for (const auto& v : vehicles_) nq += v->static_start ? v->ni : 0;
    auto residual = [&](const Vector& state, Eigen::VectorXd& rb, Eigen::VectorXd& rv) {
      Vector& ydot = work_rates_[3];
      ydot.resize(size_);
      evaluate(0.0, state, &ydot);
      rb.resize(n_);
      if (beam_) {
        beam_->internal_force(state.head(n_), Eigen::VectorXd::Zero(n_), rb);
        for (const auto& v : vehicles_) {
          for (std::size_t i = 0; i < v->wheels.size(); ++i) {
            const WheelContact& c = v->contact[i];
            if (c.on_beam) BeamDynamics::add_point_load(shapes_[v->first_wheel + i], -c.tangential_N, -c.normal_N, rb);
          }
        }
      }
      rv.resize(nq);
      Eigen::Index r = 0;
      for (const auto& v : vehicles_) {
        if (!v->static_start) continue;
        rv.segment(r, v->ni) = ydot.segment(v->offset + v->ni, v->ni);
        r += v->ni;
      }
    };
    // The vehicles' residual is judged as a force: the acceleration of each independent
    // coordinate times its mass (or inertia), relative to the load on the road. (A light wheel on
    // a stiff contact has accelerations at the rounding level of k ulp(y) / m; its force does not.)
    Eigen::VectorXd coordinate_mass(nq);
    {
      Eigen::Index r = 0;
      for (const auto& v : vehicles_) {
        if (!v->static_start) continue;
        const Eigen::VectorXd masses = mbd::mass_diagonal(v->model);
        coordinate_mass.segment(r, v->ni) = mbd::gather(masses, v->dynamics->partition().independent);
        r += v->ni;
      }
    }
    auto merit = [&](const Eigen::VectorXd& rb, const Eigen::VectorXd& rv) {
      return (rb.size() ? rb.lpNorm<Eigen::Infinity>() / weight : 0.0) +
             (rv.size() ? rv.cwiseProduct(coordinate_mass).lpNorm<Eigen::Infinity>() / weight : 0.0);
    };
    Eigen::VectorXd rb, rv;
    residual(y, rb, rv);
    double m0 = merit(rb, rv);
    // Converged at 1e-11 of the load on the road, ~10x the rounding floor of the Hertz contact
    // forces of the Table 3 vehicle (ulp(0.1 m) × 3.5e8 N/m / 11768 N ≈ 4e-13). A stiffer contact
    // has a higher floor: where Newton stops improving, below 1e-8, that floor is accepted.
    const double tolerance = 1e-11, floor_limit = 1e-8;
    int iteration = 0;
    for (; iteration < 60 && m0 > tolerance; ++iteration) {
      // Jacobian blocks at the current state (velocities zero: the rate columns are unused).
      Vector& ydot = work_rates_[4];
      ydot.resize(size_);
      evaluate(0.0, y, &ydot);
      Eigen::MatrixXd Fq = Eigen::MatrixXd::Zero(2 * W, nq), Fs = Eigen::MatrixXd::Zero(2 * W, 2 * W);
      Eigen::MatrixXd Aq = Eigen::MatrixXd::Zero(nq, nq), As = Eigen::MatrixXd::Zero(nq, 2 * W);
      const std::vector<BeamDynamics::Shape> shapes = shapes_;
      std::vector<bool> on(wheel_count_, false);
      Eigen::MatrixXd a, bs, cz, ds;
      Eigen::Index qo = 0;
      for (const auto& vp : vehicles_) {
        Vehicle& v = *vp;
        const auto wo = static_cast<Eigen::Index>(v.first_wheel), nwv = static_cast<Eigen::Index>(v.wheels.size());
        for (std::size_t i = 0; i < v.wheels.size(); ++i) on[v.first_wheel + i] = beam_ && v.contact[i].on_beam;
        vehicle_jacobian(v, 0.0, y.segment(v.offset, 2 * v.ni), ydot.segment(v.offset, 2 * v.ni), a, bs, cz, ds);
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
      residual(y, rb, rv);
      // Beam: H = K⁻¹ G, Δd0 = K⁻¹ R_b, and the surface values (w, ∂w/∂x) of both.
      Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n_, 2 * W), P = Eigen::MatrixXd::Zero(2 * W, 2 * W);
      Eigen::VectorXd dd0 = Eigen::VectorXd::Zero(n_), s0 = Eigen::VectorXd::Zero(2 * W);
      if (beam_) {
        dd0 = beam_->solve_stiffness(rb);
        Eigen::VectorXd load(n_);
        for (std::size_t j = 0; j < wheel_count_; ++j) {
          if (!on[j]) continue;
          for (int k = 0; k < 2; ++k) {
            load.setZero();
            BeamDynamics::add_point_load(shapes[j], k == 1 ? -1.0 : 0.0, k == 0 ? -1.0 : 0.0, load);
            H.col(2 * static_cast<Eigen::Index>(j) + k) = beam_->solve_stiffness(load);
          }
        }
        for (std::size_t j = 0; j < wheel_count_; ++j) {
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
      const double length_unit = beam_ ? beam_->deflection_scale_m() : 1e-3;
      Eigen::VectorXd unknown_unit(2 * W + nq), row_unit(2 * W + nq);
      unknown_unit.head(2 * W).setConstant(force_unit);
      unknown_unit.tail(nq).setConstant(length_unit);
      row_unit.head(2 * W).setConstant(1.0 / force_unit);
      row_unit.tail(nq) = coordinate_mass / force_unit;
      const Eigen::MatrixXd scaled = row_unit.asDiagonal() * m * unknown_unit.asDiagonal();
      Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(scaled);
      cod.setThreshold(1e-9);
      const Eigen::VectorXd u = unknown_unit.cwiseProduct(cod.solve(row_unit.cwiseProduct(rhs)));
      const Eigen::VectorXd dd = dd0 + H * u.head(2 * W);
      // Backtracking: keep the wheels in contact and the residual decreasing.
      double step = 1.0;
      Vector trial;
      Eigen::VectorXd rb1, rv1;
      double m1 = m0;
      for (int halving = 0; halving < 40; ++halving, step *= 0.5) {
        trial = y;
        if (beam_) trial.head(n_) += step * dd;
        qo = 0;
        for (const auto& v : vehicles_) {
          if (!v->static_start) continue;
          trial.segment(v->offset, v->ni) += step * u.segment(2 * W + qo, v->ni);
          qo += v->ni;
        }
        residual(trial, rb1, rv1);
        bool touching = true;
        for (const auto& v : vehicles_) {
          for (const WheelContact& c : v->contact) touching &= !v->static_start || c.overlap_m > 0.0;
        }
        m1 = merit(rb1, rv1);
        if (touching && m1 < m0) break;
      }
      if (!(m1 < m0)) break;  // at the rounding floor
      y = trial;
      m0 = m1;
    }
    if (!(m0 <= floor_limit)) {
      throw std::runtime_error(fmt::format("static equilibrium of the vehicles at t = 0 not found: residual {:.3e} "
                                           "after {} Newton iterations (are the wheels on the road and the "
                                           "suspension able to carry the weight?)",
                                           m0, iteration));
    }
  }

  // The static wheel loads (the moving-load model of the same axles), at rest.
  cache_valid_ = false;
  ensure(0.0, y);
  static_phase_ = false;
  cache_valid_ = false;
  const double x_ref = vehicles_.front()->contact.front().x_m;
  for (const auto& v : vehicles_) {
    for (const WheelContact& c : v->contact) static_loads_.push_back({c.x_m - x_ref, c.normal_N});
  }

  // Drive off: every body at the vehicle's speed, rolling wheels spinning at −v/R, locked
  // wheels with their mount; then the velocities are projected onto the constraints.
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
      if (v.wheels[i].law != ContactLaw::Rigid) continue;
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
    y.segment(v.offset, 2 * v.ni) = pack(v);
    v.dynamics->reset_newton_monitor();
  }
  initial_ = y;
  cache_valid_ = false;
  set_brackets(0.0, initial_);
  for (const auto& v : vehicles_) {
    for (const WheelContact& c : v->contact) {
      if (c.on_beam) first_on_ = 0.0;
    }
  }
}

}  // namespace vbi
