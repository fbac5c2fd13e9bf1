// VehicleBridgeSystem's structured Newton solve (vehicle_newton.cpp: each vehicle eliminated with
// its own block, the coupled Schur system only in the force components of the wheels on the
// deck) against the reference path: the whole (I − γJ) x = b, J by central differences of the
// right-hand side, solved by a dense LU. Three half cars: one on the deck, one straddling the
// entry (front wheel on, rear wheel on the approach), one on the approach.

#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/LU>

#include "vbi/simulate/vehicle_bridge_model.hpp"

#include "vehicle_fixtures.hpp"

namespace vbi {
namespace {

TEST(VehicleNewton, StructuredSolveWithWheelsOnAndOffTheDeckEqualsTheDenseSystem) {
  const BeamModel beam = testing::three_span_bridge();
  testing::HalfCar on, straddling, off;
  on.start = 12.0;        // both wheels on the deck
  straddling.b1 = 1.0;     // a longer wheelbase, so that its wheel on the deck is where the deck
  straddling.b2 = 3.0;     // gives: front wheel at x = 3 m of the 8 m first span, rear at −1 m
  straddling.start = 0.0;
  off.start = -5.0;       // both on the approach
  VehicleSimulationSpec spec =
      testing::vehicle_run(beam, {on.vehicle("on"), straddling.vehicle("straddling"), off.vehicle("off")}, 1.0);
  VehicleBridgeSystem system(spec);

  // The static start, moved so that the deck and every vehicle are away from rest: positions by
  // 1e-7 m (rad), well inside the wheels' static Hertz overlap of about 2e-5 m (every wheel keeps
  // its contact), rates by 1e-4 m/s.
  Vector y = system.initial_state();
  const Eigen::Index n = system.beam_coordinates();
  const Eigen::Index size = y.size();
  const auto& model = system.model();
  auto is_rate = [&](Eigen::Index j) {  // y = [d | ḋ | z_0 | z_1 | ...], z_k = [q_i | q̇_i]
    if (j < 2 * n) return j >= n;
    for (std::size_t k = system.vehicle_count(); k-- > 0;) {
      if (j >= model.offset(k)) return j >= model.offset(k) + model.vehicle(k).ni;
    }
    return false;
  };
  for (Eigen::Index i = 0; i < size; ++i) y[i] += (is_rate(i) ? 1e-4 : 1e-7) * std::cos(0.3 * static_cast<double>(i + 1));
  const double t = 0.01;
  const double gamma = 5e-4;  // g = α_f γ h / α_m of a step of about 1 ms

  // The reference: J by central differences. Increments 1e-9 m (rad) for positions, 1e-6 m/s for
  // rates: the Hertz overlap is about 2e-5 m, so the truncation error (inc/δ)² is 2e-9, and the
  // rounding error eps |f| / inc stays below 1e-6 of the contact stiffness's columns.
  Vector f0(size), fp(size), fm(size);
  Eigen::MatrixXd jacobian(size, size);
  for (Eigen::Index j = 0; j < size; ++j) {
    const double inc = is_rate(j) ? 1e-6 : 1e-9;
    Vector yp = y, ym = y;
    yp[j] += inc;
    ym[j] -= inc;
    system.rhs(t, yp, fp);
    system.rhs(t, ym, fm);
    jacobian.col(j) = (fp - fm) / (yp[j] - ym[j]);
  }
  const Eigen::MatrixXd matrix = Eigen::MatrixXd::Identity(size, size) - gamma * jacobian;
  Vector b(size);
  // A Newton residual in state units: 1e-6 m (rad) in the positions, 1e-4 m/s in the rates.
  for (Eigen::Index i = 0; i < size; ++i) b[i] = (is_rate(i) ? 1e-4 : 1e-6) * std::sin(1.3 * static_cast<double>(i) + 0.2);
  const Vector reference = matrix.partialPivLu().solve(b);

  system.rhs(t, y, f0);  // the stepper calls prepare_newton after f at the same point
  system.prepare_newton(t, y, gamma, NewtonSetup::Rebuild);
  Vector x = b;
  system.solve_newton(x);

  // The structured matrix is an approximation of I − γJ: the vehicles' blocks by forward
  // differences (increments sqrt(eps) of the tolerance scales, against the Hertz law's curvature
  // at an overlap of 2e-5 m), and it leaves out how the load's position on the deck moves with
  // the vehicle's state. Measured: 2e-4 to 3e-4 of each block's size, the same with the whole
  // 2W × 2W Schur system this replaced; with one wheel on the deck left out of the coupled system,
  // 2e-2 to 3e-2. The bound, 2e-3, lies between.
  auto check = [&](const char* what, Eigen::Index first, Eigen::Index count) {
    const double scale = reference.segment(first, count).cwiseAbs().maxCoeff();
    const double error = (x.segment(first, count) - reference.segment(first, count)).cwiseAbs().maxCoeff();
    EXPECT_LE(error, 2e-3 * scale) << what << ": max error " << error << " of " << scale;
  };
  check("beam displacements", 0, n);
  check("beam rates", n, n);
  for (std::size_t k = 0; k < system.vehicle_count(); ++k) {
    const Eigen::Index first = system.model().offset(k);
    const Eigen::Index count = (k + 1 < system.vehicle_count() ? system.model().offset(k + 1) : size) - first;
    check(spec.vehicles[k].name.c_str(), first, count);
  }
}

}  // namespace
}  // namespace vbi
