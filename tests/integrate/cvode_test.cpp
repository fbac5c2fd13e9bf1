// The SUNDIALS wrapper on problems with closed-form solutions.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "vbi/integrate/integrator.hpp"

namespace vbi {
namespace {

// Undamped oscillator x'' = -w^2 x written as y = (x, v): x(t) = cos(w t).
class Oscillator final : public OdeSystem {
 public:
  explicit Oscillator(double omega) : omega_(omega) {}
  [[nodiscard]] Eigen::Index size() const override { return 2; }
  void rhs(double, const ConstVectorRef& y, VectorRef ydot) override {
    ydot[0] = y[1];
    ydot[1] = -omega_ * omega_ * y[0];
  }
  [[nodiscard]] int event_count() const override { return 1; }
  void events(double, const ConstVectorRef& y, VectorRef g) override { g[0] = y[0]; }
  [[nodiscard]] bool has_sparse_jacobian() const override { return true; }
  void sparse_jacobian(double, const ConstVectorRef&, Eigen::SparseMatrix<double>& jac) override {
    jac.resize(2, 2);
    jac.setZero();
    jac.insert(0, 1) = 1.0;
    jac.insert(1, 0) = -omega_ * omega_;
  }
  [[nodiscard]] bool has_newton_solver() const override { return true; }
  void prepare_newton(double, const ConstVectorRef&, double gamma, NewtonSetup) override { gamma_ = gamma; }
  // (I - gamma J) x = b with J = [0 1; -w^2 0]: x1 - g x2 = b1, g w^2 x1 + x2 = b2.
  void solve_newton(VectorRef b) override {
    const double det = 1.0 + gamma_ * gamma_ * omega_ * omega_;
    const double x1 = (b[0] + gamma_ * b[1]) / det;
    const double x2 = b[1] - gamma_ * omega_ * omega_ * x1;
    b[0] = x1;
    b[1] = x2;
  }

 private:
  double omega_;
  double gamma_ = 0.0;
};

struct Variant {
  const char* name;
  IntegratorOptions options;
};

class CvodeVariants : public ::testing::TestWithParam<Variant> {};

// x(t) = cos(w t) to the requested tolerance; the first zero of x is at t = pi / (2 w).
TEST_P(CvodeVariants, OscillatorMatchesCosineAndFindsItsFirstZero) {
  const double omega = 2.0 * std::numbers::pi;
  Oscillator system(omega);
  Vector y0(2);
  y0 << 1.0, 0.0;
  Integrator integrator(system, 0.0, y0, GetParam().options);
  const AdvanceResult first = integrator.advance(1.0, 1.0);
  ASSERT_EQ(first, AdvanceResult::Event);
  // Root located to roughly the integrator tolerance (rtol 1e-10 on x).
  EXPECT_NEAR(integrator.time(), 0.25, 1e-7);
  EXPECT_EQ(integrator.events_found().at(0), -1);
  integrator.advance(1.0, 1.0);
  integrator.advance(1.0, 1.0);
  const AdvanceResult last = integrator.advance(1.0, 1.0);
  EXPECT_EQ(last, AdvanceResult::ReachedStop);
  EXPECT_DOUBLE_EQ(integrator.time(), 1.0);
  // Global error of a 1e-10 local tolerance over one period: a few 1e-9 is the expected bound.
  EXPECT_NEAR(integrator.state()[0], 1.0, 2e-8);
  EXPECT_NEAR(integrator.state()[1], 0.0, 2e-8 * omega);
  EXPECT_GT(integrator.stats().steps, 10);
}

IntegratorOptions make(IntegrationMethod m, NonlinearSolverKind n, LinearSolverKind l) {
  IntegratorOptions o;
  o.method = m;
  o.nonlinear = n;
  o.linear = l;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  return o;
}

std::string variant_name(const ::testing::TestParamInfo<Variant>& param_info) {
  return param_info.param.name;
}

INSTANTIATE_TEST_SUITE_P(
    Cvode, CvodeVariants,
    ::testing::Values(
        Variant{"AdamsFixedPoint", make(IntegrationMethod::Adams, NonlinearSolverKind::FixedPoint,
                                        LinearSolverKind::DenseDifferenceQuotient)},
        Variant{"AdamsNewtonDense", make(IntegrationMethod::Adams, NonlinearSolverKind::Newton,
                                         LinearSolverKind::DenseDifferenceQuotient)},
        Variant{"AdamsNewtonKlu", make(IntegrationMethod::Adams, NonlinearSolverKind::Newton,
                                       LinearSolverKind::SparseKlu)},
        Variant{"BdfNewtonKlu",
                make(IntegrationMethod::Bdf, NonlinearSolverKind::Newton, LinearSolverKind::SparseKlu)},
        Variant{"BdfNewtonSystemSolve", make(IntegrationMethod::Bdf, NonlinearSolverKind::Newton,
                                             LinearSolverKind::SystemProvided)}),
    variant_name);

class Throwing final : public OdeSystem {
 public:
  [[nodiscard]] Eigen::Index size() const override { return 1; }
  void rhs(double t, const ConstVectorRef&, VectorRef ydot) override {
    if (t > 0.5) throw std::runtime_error("beam state is not finite");
    ydot[0] = 1.0;
  }
};

TEST(CvodeWrapper, ExceptionInRightHandSideReachesTheCaller) {
  Throwing system;
  Integrator integrator(system, 0.0, Vector::Zero(1), IntegratorOptions{});
  EXPECT_THROW(
      {
        try {
          integrator.advance(1.0, 1.0);
        } catch (const std::runtime_error& e) {
          EXPECT_STREQ(e.what(), "beam state is not finite");
          throw;
        }
      },
      std::runtime_error);
}

TEST(CvodeWrapper, TooFewStepsIsReportedWithCallFlagAndTime) {
  Oscillator system(100.0);
  Vector y0(2);
  y0 << 1.0, 0.0;
  IntegratorOptions options;
  options.max_steps = 5;
  Integrator integrator(system, 0.0, y0, options);
  try {
    integrator.advance(10.0, 10.0);
    FAIL() << "expected an IntegrationError";
  } catch (const IntegrationError& e) {
    EXPECT_EQ(e.call(), "CVode");
    EXPECT_EQ(e.flag(), -1);  // CV_TOO_MUCH_WORK
    EXPECT_GT(e.time(), 0.0);
    EXPECT_NE(std::string(e.what()).find("CVode failed with flag -1 at t = "), std::string::npos);
  }
}

}  // namespace
}  // namespace vbi
