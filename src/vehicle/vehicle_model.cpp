#include "vbi/vehicle/vehicle_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "vbi/mbd/assembly.hpp"
#include "vbi/mbd/kinematics.hpp"
#include "vbi/vehicle/wheel_contact.hpp"

namespace vbi {

void check_vehicle_spec(const VehicleSpec& v, std::size_t index) {
  const std::string where = fmt::format("vehicle {} ('{}')", index, v.name);
  if (v.wheels.empty()) throw std::invalid_argument(where + ": has no wheels");
  if (!std::isfinite(v.speed_m_per_s)) throw std::invalid_argument(where + ": speed must be finite");
  const auto nb = static_cast<mbd::BodyIndex>(v.model.bodies.size());
  std::vector<mbd::BodyIndex> used;
  for (const WheelSpec& w : v.wheels) {
    const std::string wh = fmt::format("{}: wheel '{}'", where, w.name);
    if (w.body < 0 || w.body >= nb) throw std::invalid_argument(fmt::format("{}: body {} is not a body", wh, w.body));
    if (std::find(used.begin(), used.end(), w.body) != used.end()) {
      throw std::invalid_argument(wh + ": another wheel is already on this body");
    }
    used.push_back(w.body);
    if (!(w.radius_m > 0.0)) throw std::invalid_argument(fmt::format("{}: radius {} m must be > 0", wh, w.radius_m));
    if (is_rigid(w.law)) {
      if (w.traction != WheelTraction::FreeRolling) {
        throw std::invalid_argument(wh + ": rigid contact is for free-rolling wheels (braking or a drive torque "
                                         "needs \"hertz\" or \"linear\" contact)");
      }
      if (w.damping_N_s_per_m != 0.0) throw std::invalid_argument(wh + ": rigid contact has no contact damping");
    }
    if (kind_of(w.law) == ContactLaw::Hertz && !(law_constant(w.law) > 0.0)) {
      throw std::invalid_argument(wh + ": the Hertz constant must be > 0");
    }
    if (kind_of(w.law) == ContactLaw::Linear && !(law_constant(w.law) > 0.0)) {
      throw std::invalid_argument(wh + ": the linear contact stiffness must be > 0");
    }
    if (!(w.damping_N_s_per_m >= 0.0)) throw std::invalid_argument(wh + ": the contact damping must be >= 0");
    if (w.traction != WheelTraction::FreeRolling) {
      if (!(w.friction_coefficient >= 0.0)) throw std::invalid_argument(wh + ": the friction coefficient must be >= 0");
      if (!(w.slip_velocity_m_per_s > 0.0)) throw std::invalid_argument(wh + ": the slip velocity v_eps must be > 0");
      if (w.mount < 0 || w.mount >= nb || w.mount == w.body) {
        throw std::invalid_argument(fmt::format("{}: mount {} must be another body of the vehicle", wh, w.mount));
      }
    }
  }
}

VehicleModel build_vehicle_model(const VehicleSpec& vs, mbd::State& initial) {
  VehicleModel v;
  v.model = vs.model;
  v.wheels = vs.wheels;
  v.static_start = vs.static_start;
  v.newton = vs.newton;
  v.repartition = vs.repartition;
  v.rank_threshold = vs.rank_threshold;
  for (const WheelSpec& w : v.wheels) {
    if (w.traction != WheelTraction::Locked) continue;
    const double angle = vs.initial.q[mbd::coordinate_index(w.body, mbd::Coordinate::Phi)] -
                         vs.initial.q[mbd::coordinate_index(w.mount, mbd::Coordinate::Phi)];
    v.model.constraints.emplace_back(
        mbd::RelativeAngleConstraint{w.name + " lock", w.body, mbd::Vec2::Zero(), w.mount, mbd::Vec2::Zero(), angle});
  }
  mbd::validate(v.model);
  initial = vs.initial;
  mbd::check_coordinate_size(v.model, initial.q, "initial.q", "VehicleBridgeSystem");
  initial.qd = Eigen::VectorXd::Zero(initial.q.size());
  mbd::project_initial_conditions(v.model, 0.0, initial, v.newton);
  const Eigen::MatrixXd phi_q = mbd::constraint_jacobian(v.model, initial.q, 0.0);
  v.initial_partition = mbd::choose_partition(v.model, phi_q, v.rank_threshold);
  if (vs.initial_partition) {
    mbd::validate(v.model, *vs.initial_partition);
    if (!(mbd::pivot_ratio(phi_q, vs.initial_partition->dependent) > v.rank_threshold)) {
      throw std::invalid_argument(fmt::format("vehicle '{}': the given initial partition ({}) has a singular "
                                              "dependent block at t = 0",
                                              vs.name, mbd::describe(v.model, *vs.initial_partition)));
    }
    v.initial_partition = *vs.initial_partition;
  }
  v.ni = static_cast<Eigen::Index>(v.initial_partition.independent.size());
  v.rigid_static_N_per_m = vehicle_load_N(v.model) / static_cast<double>(v.wheels.size()) / rigid_static_overlap_m;
  return v;
}

bool same_vehicle_model(const VehicleModel& a, const VehicleModel& b) {
  const mbd::ForceElements& fa = a.model.forces;
  const mbd::ForceElements& fb = b.model.forces;
  return fa.user_forces.empty() && fb.user_forces.empty() && a.model.bodies == b.model.bodies &&
         a.model.constraints == b.model.constraints && a.model.gravity_m_per_s2 == b.model.gravity_m_per_s2 &&
         fa.springs == fb.springs && fa.rotational_springs == fb.rotational_springs &&
         fa.applied_forces == fb.applied_forces && fa.applied_torques == fb.applied_torques && a.wheels == b.wheels &&
         a.static_start == b.static_start && a.newton == b.newton && a.repartition == b.repartition &&
         a.rank_threshold == b.rank_threshold && a.initial_partition == b.initial_partition && a.ni == b.ni &&
         a.rigid_static_N_per_m == b.rigid_static_N_per_m;
}

double vehicle_load_N(const mbd::Model& model) {
  double w = 0.0;
  for (const mbd::Body& b : model.bodies) w += b.mass_kg * model.gravity_m_per_s2.norm();
  for (const mbd::AppliedForce& f : model.forces.applied_forces) w += f.force_N.norm();
  return w;
}

}  // namespace vbi
