// The vehicle room's dynamics (vbi/vehicle/vehicle_state.hpp, wheel_contact.hpp) on their own,
// without a bridge: the contact law's forces against their definitions, and the
// difference-quotient Jacobian of a quarter car standing on flat ground against the textbook
// two-mass model (body ms on the suspension ks, cs over the wheel mu on the tyre kt, ct).

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <Eigen/Dense>

#include "vbi/mbd/driving_profile.hpp"
#include "vbi/mbd/geometry.hpp"
#include "vbi/vehicle/builders.hpp"
#include "vbi/vehicle/vehicle_model.hpp"
#include "vbi/vehicle/vehicle_state.hpp"
#include "vbi/vehicle/wheel_contact.hpp"

namespace vbi {
namespace {

constexpr double g = 9.80665;

WheelSpec linear_wheel(double k, double c, double radius) {
  WheelSpec w;
  w.name = "wheel";
  w.radius_m = radius;
  w.law = LinearContact{k};
  w.damping_N_s_per_m = c;
  return w;
}

TEST(WheelContact, LinearWheelForceIsSpringPlusDamperAndNeverTensile) {
  const WheelSpec w = linear_wheel(2.0e6, 5.0e3, 0.5);
  WheelContact c;
  c.y_m = 0.5 - 1e-3;  // 1 mm into a road at z = 0
  c.vy = -0.01;        // still going down
  update_contact_forces(w, 0.0, c);
  EXPECT_DOUBLE_EQ(c.overlap_m, 1e-3);
  EXPECT_DOUBLE_EQ(c.overlap_rate, 0.01);
  EXPECT_DOUBLE_EQ(c.normal_N, 2.0e6 * 1e-3 + 5.0e3 * 0.01);
  EXPECT_EQ(c.tangential_N, 0.0);  // free rolling
  // Leaving fast: the damper would pull, the wheel lets go instead.
  c.vy = 1.0;
  update_contact_forces(w, 0.0, c);
  EXPECT_EQ(c.normal_N, 0.0);
  // Above the road: no force whatever the rate.
  c.y_m = 0.6;
  c.vy = -1.0;
  update_contact_forces(w, 0.0, c);
  EXPECT_EQ(c.normal_N, 0.0);
}

TEST(WheelContact, LockedWheelSlidingForwardFeelsFullCoulombFrictionBackwards) {
  WheelSpec w = linear_wheel(2.0e6, 0.0, 0.5);
  w.traction = WheelTraction::Locked;
  w.friction_coefficient = 0.7;
  w.slip_velocity_m_per_s = 1e-3;
  WheelContact c;
  c.y_m = 0.5 - 1e-3;
  c.vx = 13.9;  // 50 km/h, not turning: it slides at its speed
  update_contact_forces(w, 0.0, c);
  EXPECT_DOUBLE_EQ(c.slip_m_per_s, 13.9);
  EXPECT_DOUBLE_EQ(c.tangential_N, -0.7 * c.normal_N);
  // Within the regularisation band the friction is proportional to the slip.
  c.vx = 0.5e-3;
  update_contact_forces(w, 0.0, c);
  EXPECT_DOUBLE_EQ(c.tangential_N, -0.7 * c.normal_N * 0.5);
}

TEST(WheelContact, WheelLoadsActAtTheContactPointBelowTheCentre) {
  WheelSpec w = linear_wheel(2.0e6, 0.0, 0.4);
  w.body = 1;
  WheelContact c;
  c.normal_N = 1000.0;
  c.tangential_N = -200.0;
  Eigen::VectorXd external = Eigen::VectorXd::Zero(6);
  add_wheel_loads(w, c, true, external);
  const Eigen::Index k = mbd::coordinate_index(1, mbd::Coordinate::X);
  EXPECT_EQ(external[k], -200.0);
  EXPECT_EQ(external[k + 1], 1000.0);
  EXPECT_DOUBLE_EQ(external[k + 2], 0.4 * -200.0);  // (−R ŷ) × (T x̂) = R T
  EXPECT_EQ(external.head(3).squaredNorm(), 0.0);
}

TEST(VehicleState, QuarterCarJacobianOnFlatGroundIsTheTwoMassModel) {
  const double ms = 250.0, mu = 40.0, ks = 16.0e3, cs = 1.0e3, kt = 160.0e3, ct = 100.0;
  VehicleBasics basics;
  basics.name = "car";
  basics.wheel = linear_wheel(kt, ct, 0.3);
  const VehicleSpec spec = build_quarter_car(basics, QuarterCarParameters{ms, mu, ks, cs});
  check_vehicle_spec(spec, 0);
  mbd::State initial;
  const VehicleModel model = build_vehicle_model(spec, initial);
  VehicleState v(model, spec.name, initial);
  const Eigen::VectorXd z0 = v.pack();
  ASSERT_EQ(z0.size(), 2 * v.ni);
  // On flat rigid ground counted as deck (so that the road columns are taken): z = 0 under it.
  v.configure(0.0, z0);
  v.read_wheel_centres();
  for (WheelContact& c : v.contact) c.on_beam = true;
  v.update_contacts();
  Eigen::VectorXd zdot(2 * v.ni);
  v.accelerate(0.0, zdot, true);
  // Built in static equilibrium: accelerations are differences of forces of ~m g (rounding).
  EXPECT_LT(zdot.cwiseAbs().maxCoeff(), 1e-9 * g);
  EXPECT_NEAR(v.contact[0].normal_N, (ms + mu) * g, 1e-9 * (ms + mu) * g);

  VehicleJacobianScales scales;
  scales.length_m = 1e-3;
  scales.rate_m_per_s = 1e-2;
  scales.state = Eigen::VectorXd::Constant(2 * v.ni, 1e-3);
  scales.state.tail(v.ni).setConstant(1e-2);
  Eigen::MatrixXd A, Bs, Cz, Ds;
  v.jacobian(0.0, z0, zdot, scales, true, A, Bs, Cz, Ds);

  auto column_of = [&](const std::string& body) {
    mbd::BodyIndex b = -1;
    for (std::size_t i = 0; i < v.model.bodies.size(); ++i) {
      if (v.model.bodies[i].name == body) b = static_cast<mbd::BodyIndex>(i);
    }
    const Eigen::Index q = mbd::coordinate_index(b, mbd::Coordinate::Y);
    const auto& independent = v.dynamics->partition().independent;
    for (std::size_t j = 0; j < independent.size(); ++j) {
      if (independent[j] == q) return static_cast<Eigen::Index>(j);
    }
    ADD_FAILURE() << body << ".y is not an independent coordinate";
    return Eigen::Index{0};
  };
  const Eigen::Index ni = v.ni, jb = column_of("body"), jw = column_of("wheel");
  // Forward differences of a model linear in the heights: what is left is rounding, a force's
  // ~1e-16 relative over the perturbation, which is 1e-7 of max(|z|, scale): ~5e-8 m for the
  // heights, 1e-9 m/s for their rates (at rest), 1e-10 m and 1e-9 m/s for the road's height and
  // rate. Expected relative errors ~1e-9 (heights), ~2e-7 (rates), ~2e-8 (road height), ~2e-6
  // (road rate); measured 1.6e-9, 2.4e-7, 8.3e-8, 1.5e-6. The bounds are a few times those.
  auto expect_rel = [](double got, double want, double rel, const char* what) {
    EXPECT_NEAR(got / want, 1.0, rel) << what << ": " << got << " against " << want;
  };
  expect_rel(A(ni + jb, jb), -ks / ms, 1e-8, "d(body acc)/d(body y)");
  expect_rel(A(ni + jb, jw), ks / ms, 1e-8, "d(body acc)/d(wheel y)");
  expect_rel(A(ni + jw, jw), -(ks + kt) / mu, 1e-8, "d(wheel acc)/d(wheel y)");
  expect_rel(A(ni + jw, jb), ks / mu, 1e-8, "d(wheel acc)/d(body y)");
  expect_rel(A(ni + jb, ni + jb), -cs / ms, 1e-6, "d(body acc)/d(body vy)");
  expect_rel(A(ni + jw, ni + jw), -(cs + ct) / mu, 1e-6, "d(wheel acc)/d(wheel vy)");
  expect_rel(A(ni + jw, ni + jb), cs / mu, 1e-6, "d(wheel acc)/d(body vy)");
  // ż's first half is q̇_i itself: (0 + σ − 0) / σ, exactly 1, and exactly 0 for the positions.
  EXPECT_NEAR((A.topRightCorner(ni, ni) - Eigen::MatrixXd::Identity(ni, ni)).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  EXPECT_NEAR(A.topLeftCorner(ni, ni).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  // The road under the wheel: N = kt δ + ct δ̇ with δ = R − (y − w), δ̇ = −ẏ + ẇ + ẋ w'.
  expect_rel(Ds(0, 0), kt, 5e-7, "dN/dw");
  expect_rel(Ds(0, 2), ct, 1e-5, "dN/d(w rate)");
  EXPECT_NEAR(Ds(0, 1), 0.0, 1e-6 * kt);  // ẋ = 0: the slope does not press
  expect_rel(Cz(0, jw), -kt, 1e-8, "dN/d(wheel y)");
  expect_rel(Cz(0, ni + jw), -ct, 1e-5, "dN/d(wheel vy)");
  expect_rel(Bs(ni + jw, 0), kt / mu, 5e-7, "d(wheel acc)/dw");
  EXPECT_NEAR(Bs(ni + jb, 0), 0.0, 1e-6 * kt / mu);  // the body feels the road only through the wheel
  RecordProperty("d_wheel_acc_d_wheel_y_relative_error", std::to_string(A(ni + jw, jw) / (-(ks + kt) / mu) - 1.0));
}

TEST(VehicleState, MovingMassIsOneHeightDrivenAlongItsPathAndPressedByItsWeight) {
  const double m = 5000.0, K = 1.0e10, x0 = -2.0, v = 20.0;
  VehicleBasics basics;
  basics.name = "mass";
  basics.start_m = x0;
  basics.speed_m_per_s = v;
  basics.static_start = false;
  basics.wheel.radius_m = 1e-3;
  basics.wheel.law = HertzContact{K};
  const VehicleSpec spec =
      build_moving_mass(basics, MovingMassParameters{m, mbd::DrivingProfile::constant_rate(x0, v)}, 0.0);
  mbd::State initial;
  const VehicleModel model = build_vehicle_model(spec, initial);
  ASSERT_EQ(model.ni, 1);  // the height: x is driven, the angle held
  VehicleState state(model, spec.name, initial);
  // Pressed by δ₀ = (m g / K)^(2/3): the Hertz force K δ₀^1.5 carries the weight.
  const Eigen::VectorXd z0 = state.pack();
  state.configure(0.0, z0);
  state.read_wheel_centres();
  state.update_contacts();
  EXPECT_NEAR(state.contact[0].overlap_m, std::pow(m * g / K, 2.0 / 3.0), 1e-15);
  EXPECT_NEAR(state.contact[0].normal_N, m * g, 1e-9 * m * g);
  Eigen::VectorXd zdot(2);
  state.accelerate(0.0, zdot, true);
  EXPECT_NEAR(zdot(1), 0.0, 1e-9 * g);  // at rest vertically: weight and contact force balance
  // Half a second later, whatever the height: x = x₀ + v t, moving at v.
  Eigen::VectorXd z = z0;
  z(0) += 1e-4;
  state.configure(0.5, z);
  state.read_wheel_centres();
  EXPECT_NEAR(state.contact[0].x_m, x0 + v * 0.5, 1e-12);
  EXPECT_NEAR(state.contact[0].vx, v, 1e-12);
}

}  // namespace
}  // namespace vbi
