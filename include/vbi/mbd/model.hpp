#pragma once
// The description of a planar multibody system: bodies, constraints, force elements and
// gravity. A plain struct, filled in C++ (or by a case-file reader) and checked once by
// validate(); every algorithm takes it as `const Model&`, and all mutable data (state,
// partition, warm starts) lives elsewhere.
//
// Mass matrix (paper Eq. 2): N = diag(m_0, m_0, J_0, m_1, m_1, J_1, ...), J about the centre
// of mass.

#include <stdexcept>
#include <string>
#include <vector>

#include "vbi/mbd/constraints.hpp"
#include "vbi/mbd/forces.hpp"

namespace vbi::mbd {

struct Body {
  std::string name;
  double mass_kg = 0.0;
  double inertia_kg_m2 = 0.0;  ///< polar moment of inertia about the centre of mass
  friend bool operator==(const Body&, const Body&) = default;
};

struct Model {
  std::vector<Body> bodies;
  std::vector<Constraint> constraints;
  ForceElements forces;
  Vec2 gravity_m_per_s2{0.0, -9.80665};
};

/// Thrown by validate() and by algorithms handed inconsistent sizes.
class ModelError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Checks masses, inertias, body indices, unit axes, lengths, stiffnesses and profiles, and
/// that there are fewer constraint equations than coordinates. Throws ModelError naming the
/// element, the field and the bad value, e.g.
/// "constraint 2 (revolute 'crank pin'): body_j = 7 is not a body (model has 3 bodies)".
void validate(const Model& model);

[[nodiscard]] Eigen::Index coordinate_count(const Model& model);
[[nodiscard]] Eigen::Index constraint_count(const Model& model);
/// Diagonal of N.
[[nodiscard]] Eigen::VectorXd mass_diagonal(const Model& model);
/// "crank.phi" for coordinate index 2 of a body named "crank".
[[nodiscard]] std::string coordinate_name(const Model& model, Eigen::Index coordinate);
/// "revolute 'crank pin' equation 2 of 2" for a row of Phi.
[[nodiscard]] std::string constraint_row_name(const Model& model, Eigen::Index row);

/// Positions and velocities of all bodies, 3 nb entries each (see geometry.hpp).
struct State {
  Eigen::VectorXd q;
  Eigen::VectorXd qd;
};

/// A State of the model's size with every body at rest at the origin.
[[nodiscard]] State zero_state(const Model& model);
/// Sets (x, y, phi) and their rates of one body.
void set_body(State& state, BodyIndex body, const Vec2& position_m, double angle_rad,
              const Vec2& velocity_m_per_s = Vec2::Zero(), double angular_velocity_rad_per_s = 0.0);

}  // namespace vbi::mbd
