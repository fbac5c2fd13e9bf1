// The vehicle builders (vbi/vehicle/builders.hpp) against closed forms: each built multibody
// model, standing on rigid ground on linear wheels, is linearised about the state it is built in
// (the accelerations of its independent coordinates differenced, the wheel forces k δ + c δ̇ added
// at the wheel centres) and its natural frequencies compared with the textbook model's:
// the quarter car's 2-DOF closed form, the half car's 4-DOF model and the 2-DOF bounce-pitch
// closed form, the railcar's 10-DOF model (body and bogies bounce and pitch, wheelsets bounce).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "vbi/mbd/dynamics.hpp"
#include "vbi/mbd/geometry.hpp"
#include "vbi/mbd/kinematics.hpp"
#include "vbi/mbd/partition.hpp"
#include "vbi/mbd/partitioned_dynamics.hpp"
#include "vbi/vehicle/builders.hpp"

namespace vbi {
namespace {

constexpr double g = 9.80665;

// The linearised vehicle: z'' = -K dz - C dz' in its independent coordinates about the built
// state, and the accelerations there (zero in static equilibrium).
struct Linearised {
  Eigen::MatrixXd K, C;
  Eigen::VectorXd acceleration;
};

Linearised linearise_on_rigid_ground(const VehicleSpec& v) {
  const mbd::Model& model = v.model;
  const Eigen::MatrixXd phi_q = mbd::constraint_jacobian(model, v.initial.q, 0.0);
  const mbd::Partition partition = mbd::choose_partition(model, phi_q);
  mbd::PartitionedDynamics dynamics(model, partition, v.initial, mbd::NewtonOptions{1e-14, 50});
  const Eigen::Index n = dynamics.independent_count();
  const Eigen::VectorXd z0 = mbd::gather(v.initial.q, partition.independent);
  auto accelerations = [&](const Eigen::VectorXd& z, const Eigen::VectorXd& zd) {
    dynamics.solve_configuration(0.0, z, zd);
    Eigen::VectorXd external = Eigen::VectorXd::Zero(mbd::coordinate_count(model));
    for (const WheelSpec& w : v.wheels) {
      const double y = dynamics.q()[mbd::coordinate_index(w.body, mbd::Coordinate::Y)];
      const double vy = dynamics.qd()[mbd::coordinate_index(w.body, mbd::Coordinate::Y)];
      const double k = std::get<LinearContact>(w.law).spring_N_per_m;
      const double overlap = w.radius_m - y;  // rigid ground at y = 0
      const double N = overlap > 0.0 ? k * overlap - w.damping_N_s_per_m * vy : 0.0;
      mbd::add_point_force(dynamics.q(), w.body, mbd::Vec2::Zero(), mbd::Vec2(0.0, N), external);
    }
    Eigen::VectorXd zdd(n);
    dynamics.solve_accelerations(0.0, external, zdd);
    return zdd;
  };
  Linearised out;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  out.acceleration = accelerations(z0, zero);
  out.K.resize(n, n);
  out.C.resize(n, n);
  const double h = 1e-6;  // m or rad, m/s or rad/s: central differences, O(h²) truncation
  for (Eigen::Index j = 0; j < n; ++j) {
    Eigen::VectorXd dz = Eigen::VectorXd::Zero(n);
    dz[j] = h;
    out.K.col(j) = -(accelerations(z0 + dz, zero) - accelerations(z0 - dz, zero)) / (2.0 * h);
    out.C.col(j) = -(accelerations(z0, dz) - accelerations(z0, -dz)) / (2.0 * h);
  }
  return out;
}

// The squared natural frequencies of the linearised model, its rigid-body and spin modes (ω² ~ 0)
// left out.
std::vector<double> squared_frequencies(const Linearised& lin, double zero_below) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(lin.K, false);
  std::vector<double> w2;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    const std::complex<double> e = es.eigenvalues()[i];
    EXPECT_LT(std::abs(e.imag()), 1e-6 * std::abs(e) + 1e-9) << "a linearised stiffness eigenvalue is complex";
    if (e.real() > zero_below) w2.push_back(e.real());
  }
  std::sort(w2.begin(), w2.end());
  return w2;
}

// The eigenvalues s of the damped linearised model (s² + C s + K = 0), the zero modes left out,
// ordered by imaginary part then real part.
std::vector<std::complex<double>> damped_eigenvalues(const Eigen::MatrixXd& K, const Eigen::MatrixXd& C,
                                                     double zero_below) {
  const Eigen::Index n = K.rows();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  A.topRightCorner(n, n).setIdentity();
  A.bottomLeftCorner(n, n) = -K;
  A.bottomRightCorner(n, n) = -C;
  Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
  std::vector<std::complex<double>> s;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    if (std::abs(es.eigenvalues()[i]) > zero_below) s.push_back(es.eigenvalues()[i]);
  }
  std::sort(s.begin(), s.end(), [](auto a, auto b) { return a.imag() != b.imag() ? a.imag() < b.imag() : a.real() < b.real(); });
  return s;
}

std::string sci(double v) { return fmt::format("{:.3e}", v); }

double max_ratio_error(const std::vector<double>& built, const std::vector<double>& expected) {
  double e = 0.0;
  for (std::size_t i = 0; i < std::min(built.size(), expected.size()); ++i) e = std::max(e, std::abs(built[i] / expected[i] - 1.0));
  return e;
}

// The textbook model's M⁻¹K (and M⁻¹C) from springs between linear combinations of its coordinates.
struct Analytic {
  explicit Analytic(Eigen::VectorXd masses)
      : M(std::move(masses)), K(Eigen::MatrixXd::Zero(M.size(), M.size())), C(Eigen::MatrixXd::Zero(M.size(), M.size())) {}
  // A spring-damper on the relative displacement b · u.
  void spring(const Eigen::VectorXd& b, double k, double c) {
    K += k * b * b.transpose();
    C += c * b * b.transpose();
  }
  [[nodiscard]] Eigen::VectorXd e(Eigen::Index i) const { return Eigen::VectorXd::Unit(M.size(), i); }
  [[nodiscard]] std::vector<double> squared_frequencies() const {
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, Eigen::MatrixXd(M.asDiagonal()));
    std::vector<double> w2(es.eigenvalues().data(), es.eigenvalues().data() + es.eigenvalues().size());
    return w2;
  }
  [[nodiscard]] Eigen::MatrixXd mass_normalised(const Eigen::MatrixXd& X) const { return M.cwiseInverse().asDiagonal() * X; }
  Eigen::VectorXd M;
  Eigen::MatrixXd K, C;
};

VehicleBasics linear_wheels(double k, double c, double radius) {
  VehicleBasics b;
  b.name = "v";
  b.start_m = 3.0;
  b.speed_m_per_s = 10.0;
  b.wheel.radius_m = radius;
  b.wheel.law = LinearContact{k};
  b.wheel.damping_N_s_per_m = c;
  return b;
}

void expect_static_equilibrium(const Linearised& lin, const char* what) {
  // Each acceleration is a difference of forces of ~m g; 1e-9 g is rounding in the free lengths.
  EXPECT_LT(lin.acceleration.cwiseAbs().maxCoeff(), 1e-9 * g) << what << " is not built in static equilibrium";
}

TEST(VehicleBuilders, QuarterCarFrequenciesMatchTwoDofClosedForm) {
  const QuarterCarParameters p{250.0, 40.0, 16.0e3, 1.0e3};  // a passenger car's corner
  const double kt = 160.0e3, ct = 100.0;
  const VehicleSpec v = build_quarter_car(linear_wheels(kt, ct, 0.3), p);
  ASSERT_EQ(v.model.bodies.size(), 2U);
  EXPECT_EQ(v.model.bodies[0].name, "body");
  EXPECT_EQ(v.model.bodies[1].name, "wheel");
  const Linearised lin = linearise_on_rigid_ground(v);
  expect_static_equilibrium(lin, "the quarter car");
  const std::vector<double> w2 = squared_frequencies(lin, 1e-3);
  ASSERT_EQ(w2.size(), 2U);
  // ω² = (A ∓ √(A² − 4 ks kt / (ms mu))) / 2, A = ks/ms + (ks + kt)/mu.
  const double ms = p.sprung_mass_kg, mu = p.unsprung_mass_kg, ks = p.suspension_stiffness_N_per_m;
  const double A = ks / ms + (ks + kt) / mu;
  const double root = std::sqrt(A * A - 4.0 * ks * kt / (ms * mu));
  // 1e-7: the central differences' truncation and rounding (step 1e-6 m).
  EXPECT_NEAR(w2[0] / (0.5 * (A - root)), 1.0, 1e-7);
  EXPECT_NEAR(w2[1] / (0.5 * (A + root)), 1.0, 1e-7);
  RecordProperty("max_relative_error",
                 sci(std::max(std::abs(w2[0] / (0.5 * (A - root)) - 1.0), std::abs(w2[1] / (0.5 * (A + root)) - 1.0))));
}

TEST(VehicleBuilders, HalfCarBounceAndPitchMatchTheFourDofModel) {
  HalfCarParameters p;
  p.body_mass_kg = 1200.0;
  p.body_pitch_inertia_kg_m2 = 1800.0;
  p.wheelbase_m = 2.7;
  p.centre_of_mass_m = 1.1;  // ahead of mid-wheelbase: the static loads and the modes differ front to rear
  p.front_unsprung_mass_kg = 80.0;
  p.rear_unsprung_mass_kg = 70.0;
  p.front_suspension_stiffness_N_per_m = 40.0e3;
  p.rear_suspension_stiffness_N_per_m = 30.0e3;
  p.front_suspension_damping_N_s_per_m = 3.0e3;
  p.rear_suspension_damping_N_s_per_m = 2.5e3;
  const double kt = 350.0e3, ct = 200.0;
  const VehicleSpec v = build_half_car(linear_wheels(kt, ct, 0.3), p);
  const Linearised lin = linearise_on_rigid_ground(v);
  expect_static_equilibrium(lin, "the half car");
  // [z_body, θ_body, z_front, z_rear]; the front axle is d ahead of the centre of mass.
  Analytic a(Eigen::Vector4d(p.body_mass_kg, p.body_pitch_inertia_kg_m2, p.front_unsprung_mass_kg, p.rear_unsprung_mass_kg));
  const double front = p.centre_of_mass_m, rear = -(p.wheelbase_m - p.centre_of_mass_m);
  a.spring(a.e(2) - a.e(0) - front * a.e(1), p.front_suspension_stiffness_N_per_m, p.front_suspension_damping_N_s_per_m);
  a.spring(a.e(3) - a.e(0) - rear * a.e(1), p.rear_suspension_stiffness_N_per_m, p.rear_suspension_damping_N_s_per_m);
  a.spring(a.e(2), kt, ct);
  a.spring(a.e(3), kt, ct);
  const std::vector<double> built = squared_frequencies(lin, 1e-3), expected = a.squared_frequencies();
  ASSERT_EQ(built.size(), expected.size());
  for (std::size_t i = 0; i < built.size(); ++i) {
    // 2e-6: the differences' error, and the links' lever: the axle centres sit 3 to 4 mm above
    // and below the body's (their static tyre overlaps differ by 7 mm), so the body's pitch drags
    // each axle along x by that per radian, adding m_u (4e-3 m)² ~ 1e-3 kg m² (7e-7) to its
    // inertia. (The body's height is the one at which the tilted springs' push returned through
    // the links leaves no pitch stiffness: builders.cpp, balanced_height.)
    EXPECT_NEAR(built[i] / expected[i], 1.0, 2e-6) << "mode " << i;  // measured 8.2e-7
  }
  RecordProperty("max_relative_error", sci(max_ratio_error(built, expected)));
  // Damping: the damped eigenvalues of the state matrix, built against the 4-DOF model's.
  const auto sb = damped_eigenvalues(lin.K, lin.C, 1e-3);
  const auto sa = damped_eigenvalues(a.mass_normalised(a.K), a.mass_normalised(a.C), 1e-3);
  ASSERT_EQ(sb.size(), sa.size());
  for (std::size_t i = 0; i < sb.size(); ++i) EXPECT_LT(std::abs(sb[i] - sa[i]) / std::abs(sa[i]), 2e-6) << "mode " << i;
}

TEST(VehicleBuilders, HalfCarOnStiffTyresHasTheBouncePitchClosedForm) {
  // Light unsprung masses on stiff tyres: the body on the two suspensions in series with the
  // tyres, k_e = k kt / (k + kt), whose bounce and pitch have the closed form
  //   ω² = (A + C ∓ √((A − C)² + 4 B²)) / 2,  A = (kf + kr)/m, C = (kf a² + kr b²)/I,
  //   B² = (kr b − kf a)² / (m I).
  HalfCarParameters p;
  p.body_mass_kg = 1500.0;
  p.body_pitch_inertia_kg_m2 = 2500.0;
  p.wheelbase_m = 2.8;
  p.centre_of_mass_m = 1.2;
  p.front_unsprung_mass_kg = p.rear_unsprung_mass_kg = 0.15;  // 1e-4 of the body
  p.front_suspension_stiffness_N_per_m = 35.0e3;
  p.rear_suspension_stiffness_N_per_m = 38.0e3;
  const double kt = 3.5e7;  // 1000 times the suspension
  const VehicleSpec v = build_half_car(linear_wheels(kt, 0.0, 0.3), p);
  const std::vector<double> w2 = squared_frequencies(linearise_on_rigid_ground(v), 1e-3);
  ASSERT_EQ(w2.size(), 4U);
  const double kf = p.front_suspension_stiffness_N_per_m * kt / (p.front_suspension_stiffness_N_per_m + kt);
  const double kr = p.rear_suspension_stiffness_N_per_m * kt / (p.rear_suspension_stiffness_N_per_m + kt);
  const double a = p.centre_of_mass_m, b = p.wheelbase_m - a, m = p.body_mass_kg, I = p.body_pitch_inertia_kg_m2;
  const double A = (kf + kr) / m, C = (kf * a * a + kr * b * b) / I, B2 = (kr * b - kf * a) * (kr * b - kf * a) / (m * I);
  const double root = std::sqrt((A - C) * (A - C) + 4.0 * B2);
  // 1e-6: the neglected unsprung masses shift the body's ω² by (m_u / m)(ω² / ω_u²) ~ 1e-4 x
  // 1e-3 = 1e-7, ω_u² = kt / m_u the wheel hop's (measured 1.2e-10).
  EXPECT_NEAR(w2[0] / (0.5 * (A + C - root)), 1.0, 1e-6);
  EXPECT_NEAR(w2[1] / (0.5 * (A + C + root)), 1.0, 1e-6);
  RecordProperty("relative_errors", sci(w2[0] / (0.5 * (A + C - root)) - 1.0) + " " +
                                        sci(w2[1] / (0.5 * (A + C + root)) - 1.0));
}

// An ICE 3 middle coach's numbers (TTB-2D's 2D values from Goicolea 2014, cases/trains/ice3.toml).
RailcarParameters ice3_coach() {
  RailcarParameters p;
  p.body_mass_kg = 47800.0;
  p.body_pitch_inertia_kg_m2 = 1957888.0;
  p.bogie_mass_kg = 3500.0;
  p.bogie_pitch_inertia_kg_m2 = 1715.0;
  p.wheelset_mass_kg = 1800.0;
  p.bogie_spacing_m = 17.375;
  p.axle_spacing_m = 2.5;
  p.primary_stiffness_N_per_m = 2.4e6;
  p.primary_damping_N_s_per_m = 2.0e4;
  p.secondary_stiffness_N_per_m = 7.0e5;
  p.secondary_damping_N_s_per_m = 4.0e4;
  p.length_m = 24.775;
  return p;
}

// The 10-DOF model [z_b, θ_b, z_1, θ_1, z_2, θ_2, z_w1 ... z_w4] of one car on linear wheels.
Analytic ten_dof(const RailcarParameters& p, double kc, double cc) {
  Eigen::VectorXd masses(10);
  masses << p.body_mass_kg, p.body_pitch_inertia_kg_m2, p.bogie_mass_kg, p.bogie_pitch_inertia_kg_m2, p.bogie_mass_kg,
      p.bogie_pitch_inertia_kg_m2, p.wheelset_mass_kg, p.wheelset_mass_kg, p.wheelset_mass_kg, p.wheelset_mass_kg;
  Analytic a(masses);
  const double d = std::isnan(p.centre_of_mass_m) ? 0.5 * p.bogie_spacing_m : p.centre_of_mass_m;
  const double bogie_x[2] = {d, d - p.bogie_spacing_m};  // from the body's centre of mass, +x forward
  for (int k = 0; k < 2; ++k) {
    a.spring(a.e(2 + 2 * k) - a.e(0) - bogie_x[k] * a.e(1), p.secondary_stiffness_N_per_m, p.secondary_damping_N_s_per_m);
    for (int j = 0; j < 2; ++j) {
      const double x = j == 0 ? 0.5 * p.axle_spacing_m : -0.5 * p.axle_spacing_m;  // from the bogie centre
      const Eigen::Index w = 6 + 2 * k + j;
      a.spring(a.e(w) - a.e(2 + 2 * k) - x * a.e(3 + 2 * k), p.primary_stiffness_N_per_m, p.primary_damping_N_s_per_m);
      a.spring(a.e(w), kc, cc);
    }
  }
  return a;
}

void expect_railcar_matches_ten_dof(const RailcarParameters& p, double tolerance) {
  const double kc = 1.5e9, cc = 0.0;  // a linearised wheel-rail contact
  const VehicleSpec v = build_railcar(linear_wheels(kc, cc, 0.46), p);
  const Linearised lin = linearise_on_rigid_ground(v);
  expect_static_equilibrium(lin, "the railcar");
  const Analytic a = ten_dof(p, kc, cc);
  const std::vector<double> built = squared_frequencies(lin, 1e-2), expected = a.squared_frequencies();
  ASSERT_EQ(built.size(), 10U);
  for (std::size_t i = 0; i < built.size(); ++i) {
    EXPECT_NEAR(built[i] / expected[i], 1.0, tolerance) << "mode " << i << ": " << std::sqrt(expected[i]) / (2 * M_PI) << " Hz";
  }
  ::testing::Test::RecordProperty("max_relative_error", sci(max_ratio_error(built, expected)));
  const auto sb = damped_eigenvalues(lin.K, lin.C, 1e-2);
  const auto sa = damped_eigenvalues(a.mass_normalised(a.K), a.mass_normalised(a.C), 1e-2);
  ASSERT_EQ(sb.size(), sa.size());
  for (std::size_t i = 0; i < sb.size(); ++i) EXPECT_LT(std::abs(sb[i] - sa[i]) / std::abs(sa[i]), tolerance) << "mode " << i;
}

TEST(VehicleBuilders, RailcarTenFrequenciesMatchTheTenDofModel) {
  // Body bounce and pitch (~1 Hz), bogie bounce and pitch (~6-10 Hz) and the wheelsets on the
  // contact (~150 Hz). 1e-8: the differences' error (measured 5e-11); the car is symmetric, so
  // every centre is at one height and the model is the 10-DOF one exactly (the suspension pairs
  // cancel the preloaded springs' tilt).
  expect_railcar_matches_ten_dof(ice3_coach(), 1e-8);
}

TEST(VehicleBuilders, RailcarWithOffsetCentreOfMassMatchesTheTenDofModel) {
  // The Eurostar EC1's layout (TTB-2D, from Doménech 2014): the body's centre of mass 5.448 m
  // behind the front bogie of 18.7 m: the bogies carry 71 % and 29 % of the body, and their
  // centres sit at their wheelsets' heights, 1e-4 m apart (the contact overlaps): the body's
  // pitch drags them along x with a lever of 1e-4 m, adding (2200 + 2 x 1700) kg (1e-4 m)² to
  // its inertia, 1e-11 of it: the 1e-8 is the differences' (measured 2e-10).
  RailcarParameters p;
  p.body_mass_kg = 35860.0;
  p.body_pitch_inertia_kg_m2 = 1658000.0;
  p.bogie_mass_kg = 2200.0;
  p.bogie_pitch_inertia_kg_m2 = 1900.0;
  p.wheelset_mass_kg = 1700.0;
  p.bogie_spacing_m = 18.7;
  p.axle_spacing_m = 3.0;
  p.centre_of_mass_m = 5.448;
  p.primary_stiffness_N_per_m = 2.6e6;
  p.primary_damping_N_s_per_m = 1.2e4;
  p.secondary_stiffness_N_per_m = 9.0e4;
  p.secondary_damping_N_s_per_m = 2.0e4;
  expect_railcar_matches_ten_dof(p, 1e-8);
}

TEST(VehicleBuilders, RailcarBodiesSitWhereTheGeometrySays) {
  const RailcarParameters p = ice3_coach();
  VehicleBasics b = linear_wheels(1.5e9, 0.0, 0.46);
  b.start_m = 30.0;
  const VehicleSpec v = build_railcar(b, p);
  const std::vector<std::string> names{"body", "front_bogie", "rear_bogie", "wheelset1", "wheelset2", "wheelset3", "wheelset4"};
  ASSERT_EQ(v.model.bodies.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(v.model.bodies[i].name, names[i]);
  auto x = [&](int body) { return v.initial.q[mbd::coordinate_index(body, mbd::Coordinate::X)]; };
  // Exact sums of the given lengths (to rounding, 1e-12 m).
  EXPECT_NEAR(x(3), 30.0, 1e-12);
  EXPECT_NEAR(x(1), 30.0 - 1.25, 1e-12);
  EXPECT_NEAR(x(0), 30.0 - 1.25 - 17.375 / 2, 1e-12);
  EXPECT_NEAR(x(2), 30.0 - 1.25 - 17.375, 1e-12);
  EXPECT_NEAR(x(6), 30.0 - 2.5 - 17.375, 1e-12);
  ASSERT_EQ(v.wheels.size(), 4U);
  EXPECT_EQ(v.wheels[0].name, "wheelset1");
  EXPECT_EQ(v.wheels[3].mount, 2);  // the rear bogie
  // The wheel carries a quarter of the car's weight: overlap m g / (4 kc).
  const double weight = (p.body_mass_kg + 2 * p.bogie_mass_kg + 4 * p.wheelset_mass_kg) * g;
  EXPECT_NEAR(0.46 - v.initial.q[mbd::coordinate_index(3, mbd::Coordinate::Y)], weight / 4 / 1.5e9, 1e-15);
}

TEST(VehicleBuilders, CountedCarsAreALengthApartAndNamedByCar) {
  const RailcarParameters p = ice3_coach();
  const VehicleSpec v = build_railcar(linear_wheels(1.5e9, 0.0, 0.46), p, 3);
  ASSERT_EQ(v.model.bodies.size(), 21U);
  EXPECT_EQ(v.model.bodies[0].name, "car1.body");
  EXPECT_EQ(v.model.bodies[8].name, "car2.front_bogie");
  EXPECT_EQ(v.wheels.size(), 12U);
  EXPECT_EQ(v.wheels[4].name, "car2.wheelset1");
  for (int car = 0; car < 3; ++car) {
    // The leading axle of car k is (k - 1) lengths behind the start (rounding: 1e-12 m).
    EXPECT_NEAR(v.initial.q[mbd::coordinate_index(7 * car + 3, mbd::Coordinate::X)], 3.0 - car * p.length_m, 1e-12);
  }
}

TEST(VehicleBuilders, TrainPlacesDifferentCarsCouplerToCoupler) {
  RailcarParameters power = ice3_coach(), coach = ice3_coach();
  power.name = "power";
  power.length_m = 25.835;
  power.front_overhang_m = 4.76;  // TTB-2D's ICE 3 end car: 4.76 m ahead of its front bogie, 3.7 m behind the rear
  coach.name = "coach";
  const VehicleSpec v = build_train(linear_wheels(1.5e9, 0.0, 0.46), {power, coach});
  // The power car's rear end is 25.835 m behind its front; the coach's leading axle 3.7 - 1.25 m
  // behind that; the power car's front 4.76 - 1.25 m ahead of the start.
  const double front = 3.0 + 4.76 - 1.25;
  EXPECT_NEAR(v.initial.q[mbd::coordinate_index(7 + 3, mbd::Coordinate::X)], front - 25.835 - (3.7 - 1.25), 1e-12);
  EXPECT_EQ(v.model.bodies[7].name, "coach.body");
}

TEST(VehicleBuilders, TrainCarsAsSeparateVehiclesStandWhereTheTrainHasThem) {
  RailcarParameters power = ice3_coach(), coach = ice3_coach();
  power.name = "power";
  power.length_m = 25.835;
  power.front_overhang_m = 4.76;
  coach.name = "coach";
  const VehicleBasics basics = linear_wheels(1.5e9, 0.0, 0.46);
  const VehicleSpec train = build_train(basics, {power, coach});
  const std::vector<VehicleSpec> cars = build_train_cars(basics, {power, coach});
  ASSERT_EQ(cars.size(), 2U);
  EXPECT_EQ(cars[1].name, "v.coach");
  EXPECT_EQ(cars[1].model.bodies[0].name, "body");
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(cars[k].initial.q, train.initial.q.segment(static_cast<Eigen::Index>(21 * k), 21));  // bit for bit
  }
}

// PartitionedDynamics solves the equations of motion in the independent coordinates (the
// reduced mass matrix Bᵀ N B, Cholesky) instead of the augmented matrix [N Φ_qᵀ; Φ_q 0]: the same
// accelerations and multipliers as the augmented LU of mbd::solve_accelerations (the reference),
// at states away from equilibrium, moving and pitching, with forces on the wheels, for each
// built vehicle type (the railcar's light wheelsets under a 48 t body, the half car's 0.05 kg
// spin-free wheels are the ill-conditioned cases). Bound: 1e-9 of the largest acceleration and
// multiplier (both solves are backward stable; the condition number of the augmented matrix,
// ~1e6 from the mass ratios, times the rounding unit).
TEST(VehicleBuilders, ReducedAccelerationSolveMatchesTheAugmentedSystem) {
  HalfCarParameters half;
  half.body_mass_kg = 1200.0;
  half.body_pitch_inertia_kg_m2 = 1800.0;
  half.wheelbase_m = 2.7;
  half.centre_of_mass_m = 1.1;
  half.front_unsprung_mass_kg = 80.0;
  half.rear_unsprung_mass_kg = 70.0;
  half.front_suspension_stiffness_N_per_m = 40.0e3;
  half.rear_suspension_stiffness_N_per_m = 30.0e3;
  half.front_suspension_damping_N_s_per_m = 3.0e3;
  half.rear_suspension_damping_N_s_per_m = 2.5e3;
  const std::vector<std::pair<std::string, VehicleSpec>> vehicles{
      {"half car", build_half_car(linear_wheels(350.0e3, 200.0, 0.3), half)},
      {"railcar", build_railcar(linear_wheels(1.5e9, 0.0, 0.46), ice3_coach())}};
  for (const auto& [name, v] : vehicles) {
    const mbd::Model& model = v.model;
    const Eigen::Index n = mbd::coordinate_count(model);
    const mbd::Partition partition = mbd::choose_partition(model, mbd::constraint_jacobian(model, v.initial.q, 0.0));
    mbd::PartitionedDynamics dynamics(model, partition, v.initial, mbd::NewtonOptions{1e-14, 50});
    const Eigen::Index ni = dynamics.independent_count();
    for (int trial = 0; trial < 3; ++trial) {
      // Independent coordinates moved by up to 2 cm / 0.02 rad, rates of up to 0.5 (m or rad)/s.
      Eigen::VectorXd z = mbd::gather(v.initial.q, partition.independent);
      Eigen::VectorXd zd(ni);
      for (Eigen::Index j = 0; j < ni; ++j) {
        z[j] += 0.02 * std::sin(1.7 * static_cast<double>(j + 1) + trial);
        zd[j] = 0.5 * std::cos(0.9 * static_cast<double>(j + 1) - trial) + (trial == 2 ? 30.0 : 0.0) * (j == 0);
      }
      dynamics.solve_configuration(0.0, z, zd);
      Eigen::VectorXd external = Eigen::VectorXd::Zero(n);
      for (const WheelSpec& w : v.wheels) {
        mbd::add_point_force(dynamics.q(), w.body, mbd::Vec2::Zero(), mbd::Vec2(-0.1e4 * trial, 5.0e4), external);
      }
      Eigen::VectorXd zdd(ni);
      dynamics.solve_accelerations(0.0, external, zdd);
      Eigen::VectorXd qdd(n), lambda(mbd::constraint_count(model));
      mbd::solve_accelerations(model, dynamics.q(), dynamics.qd(), 0.0, external, qdd, lambda);
      const double acc_scale = qdd.cwiseAbs().maxCoeff(), force_scale = lambda.cwiseAbs().maxCoeff();
      const double acc_error = (dynamics.qdd() - qdd).cwiseAbs().maxCoeff() / acc_scale;
      const double lambda_error = (dynamics.lambda() - lambda).cwiseAbs().maxCoeff() / force_scale;
      EXPECT_LT(acc_error, 1e-9) << name << ", state " << trial;
      EXPECT_LT(lambda_error, 1e-9) << name << ", state " << trial;
      EXPECT_LT((zdd - mbd::gather(qdd, partition.independent)).cwiseAbs().maxCoeff() / acc_scale, 1e-9) << name;
      std::printf("[ measured ] %s, state %d: accelerations %.1e, multipliers %.1e of their largest\n", name.c_str(),
                  trial, acc_error, lambda_error);
    }
  }
}

TEST(VehicleBuilders, BadParametersNameTheirField) {
  RailcarParameters p = ice3_coach();
  p.axle_spacing_m = 18.0;
  try {
    (void)build_railcar(linear_wheels(1.5e9, 0.0, 0.46), p);
    FAIL() << "expected VehicleBuildError";
  } catch (const VehicleBuildError& e) {
    EXPECT_NE(std::string(e.what()).find("axle_spacing"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)build_railcar(linear_wheels(1.5e9, 0.0, 0.46), ice3_coach(), 0), VehicleBuildError);
  RailcarParameters no_length = ice3_coach();
  no_length.length_m = 0.0;
  EXPECT_THROW((void)build_railcar(linear_wheels(1.5e9, 0.0, 0.46), no_length, 2), VehicleBuildError);
}

TEST(VehicleBuilders, SprungMassStandsOnItsSpringLikeTheYangYauCase) {
  // Yang & Yau's 5750 kg on 1595 kN/m: the spring's free length is 0.5 m + M g / k, as
  // cases/yang_yau_1997.toml writes it by hand (0.5353531 m, 7 digits).
  VehicleBasics b;
  b.wheel.radius_m = 0.5;
  b.wheel.law = RigidContact{};
  const VehicleSpec v = build_sprung_mass(b, SprungMassParameters{5750.0, 1595e3, 0.0, 0.1});
  ASSERT_EQ(v.model.forces.springs.size(), 1U);
  EXPECT_NEAR(v.model.forces.springs[0].free_length_m, 0.5353531, 5e-8);
  EXPECT_EQ(v.model.bodies[0].name, "mass");
  EXPECT_EQ(v.wheels.size(), 1U);
}

}  // namespace
}  // namespace vbi
