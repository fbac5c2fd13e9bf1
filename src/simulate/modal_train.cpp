// A train of linear railcars on the modal beam, Newmark's average acceleration at a fixed step
// (vbi/simulate/modal_train.hpp has the equations).

#include "vbi/simulate/modal_train.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "vbi/beam/element.hpp"
#include "vbi/beam/mode_cutoff.hpp"
#include "vbi/beam/modes.hpp"
#include "vbi/beam/spd_solver.hpp"
#include "beam_modes_through.hpp"

namespace vbi {

namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;
constexpr double newmark_beta = 0.25, newmark_gamma = 0.5;
constexpr int car_dofs = 10;
constexpr int first_wheelset = 6;  // z = [y_B, θ_B, y_f, θ_f, y_r, θ_r, y_1 .. y_4]
constexpr std::size_t wheels_per_car = 4;  // Impl::wheels holds them car by car, front to rear
// 40 steps a period of the highest frequency resolved: the peaks within ~0.5 % of the step → 0
// limit (measured on the 20 m deck of cases/rail_ss_20m.toml, tests/simulate/modal_train_test.cpp).
constexpr int steps_per_period = 40;
constexpr long stop_poll_steps = 4096;
using CarMatrix = Eigen::Matrix<double, car_dofs, car_dofs>;
using CarVector = Eigen::Matrix<double, car_dofs, 1>;

/// The largest |value| of a sampled signal, each local extreme refined by the parabola through
/// it and its two neighbours (the signal's peak between samples, to O(h⁴) for a smooth one).
class PeakTracker {
 public:
  void add(double v) {
    peak_ = std::max(peak_, std::abs(v));
    if (count_ >= 2) {
      for (const double s : {1.0, -1.0}) {  // maxima of v and of −v
        const double y0 = s * y0_, y1 = s * y1_, y2 = s * v;
        const double curvature = 2.0 * y1 - y0 - y2;
        if (y1 >= y0 && y1 >= y2 && curvature > 0.0) peak_ = std::max(peak_, y1 + (y2 - y0) * (y2 - y0) / (8.0 * curvature));
      }
    }
    y0_ = y1_;
    y1_ = v;
    ++count_;
  }
  [[nodiscard]] double peak() const { return peak_; }

 private:
  double y0_ = 0.0, y1_ = 0.0, peak_ = 0.0;
  long count_ = 0;
};

}  // namespace

const char* to_string(ModalTrainStatus status) {
  switch (status) {
    case ModalTrainStatus::Ok:
      return "ok";
    case ModalTrainStatus::ContactLost:
      return "failed";
    case ModalTrainStatus::Interrupted:
      return "interrupted";
  }
  return "?";
}

struct ModalTrainModel::Impl {
  ModalTrainSpec spec;
  double length_L = 0.0;  // the beam's
  // Beam: the kept modes on the active DOFs, their frequencies, the effective matrix.
  Eigen::MatrixXd phi;
  Eigen::VectorXd omega;
  std::vector<double> f_Hz;
  Eigen::MatrixXd damping;     // Φᵀ C Φ
  Eigen::MatrixXd beam_khat;   // Ω² + a₀ I + a₁ D
  Eigen::PartialPivLU<Eigen::MatrixXd> beam_khat_lu;  // when no wheel is on the deck
  int counted = 0;  // the first `counted` modes count in the acceleration
  // Per element: the kept modes on its 6 local DOFs (rows), and each deck probe's residual
  // flexibility (K⁻¹ − Φ Ω⁻² Φᵀ) n_p there (6 × probes).
  std::vector<Eigen::Matrix<double, 6, Eigen::Dynamic>> element_modes;
  std::vector<Eigen::Matrix<double, 6, Eigen::Dynamic>> element_residual;
  // Deck probes: φ(x_p) over the kept modes, the counted ones for the acceleration.
  std::vector<Eigen::VectorXd> probe_phi, probe_phi_counted;
  // Cars: masses (diagonal), damping, and the inverse of the effective matrix.
  struct Car {
    CarVector mass;
    CarMatrix damping, khat_inverse;
  };
  std::vector<Car> cars;
  struct Wheel {
    double x0 = 0.0;        // at t = 0
    std::size_t car = 0;
    int dof = 0;            // first_wheelset + 0..3
    double static_N = 0.0;  // N0
    double k = 0.0;         // the linearised contact
    double khat = 0.0;      // k + a₁ c
  };
  std::vector<Wheel> wheels;
  std::vector<TrainAxle> static_loads;
  double train_length = 0.0;
  double hop_Hz = 0.0;
  double dt = 0.0, a0 = 0.0, a1 = 0.0;

  // The kept modes' φ and φ' at x on the beam, and the element's residual rows.
  struct Shape {
    Eigen::VectorXd phi, slope;
    int element = 0;
    Eigen::Matrix<double, 6, 1> n_w;  // the Hermite shape functions of w at x
  };
  void shape_at(double x, Shape& s) const {
    const BeamLocation loc = spec.beam->locate(x);
    const auto n = element_shape_functions(loc.xi, spec.beam->elements()[static_cast<std::size_t>(loc.element)].length_m);
    const auto& modes = element_modes[static_cast<std::size_t>(loc.element)];
    s.element = loc.element;
    s.n_w = n.row(1).transpose();
    s.phi.noalias() = modes.transpose() * s.n_w;
    s.slope.noalias() = modes.transpose() * n.row(2).transpose();
  }

  void build_modes(double keep_Hz);
  void build_cars();
  void build_probes();
};

namespace {

/// The car's 10-DOF mass, stiffness and damping (suspension only; the contact is added after).
void railcar_matrices(const RailcarParameters& p, CarVector& m, CarMatrix& k, CarMatrix& c) {
  m << p.body_mass_kg, p.body_pitch_inertia_kg_m2, p.bogie_mass_kg, p.bogie_pitch_inertia_kg_m2, p.bogie_mass_kg,
      p.bogie_pitch_inertia_kg_m2, p.wheelset_mass_kg, p.wheelset_mass_kg, p.wheelset_mass_kg, p.wheelset_mass_kg;
  k.setZero();
  c.setZero();
  // A spring-damper on the relative displacement bᵀ z.
  const auto spring = [&](const CarVector& b, double stiffness, double damping) {
    k += stiffness * b * b.transpose();
    c += damping * b * b.transpose();
  };
  const auto e = [](int i) { return CarVector::Unit(i); };
  const double d = std::isnan(p.centre_of_mass_m) ? 0.5 * p.bogie_spacing_m : p.centre_of_mass_m;
  const double bogie_x[2] = {d, d - p.bogie_spacing_m};  // from the body's centre of mass, x forward
  for (int b = 0; b < 2; ++b) {
    // Secondary: the bogie centre against the body point above it (y_B + x θ_B).
    spring(e(2 + 2 * b) - e(0) - bogie_x[b] * e(1), p.secondary_stiffness_N_per_m, p.secondary_damping_N_s_per_m);
    for (int w = 0; w < 2; ++w) {
      const double x = w == 0 ? 0.5 * p.axle_spacing_m : -0.5 * p.axle_spacing_m;  // from the bogie centre
      spring(e(first_wheelset + 2 * b + w) - e(2 + 2 * b) - x * e(3 + 2 * b), p.primary_stiffness_N_per_m,
             p.primary_damping_N_s_per_m);
    }
  }
}

}  // namespace

void ModalTrainModel::Impl::build_modes(double keep_Hz) {
  const BeamModel& beam = *spec.beam;
  const int n_active = beam.active_dof_count();
  ModeOptions options;
  options.dense_limit = std::max(options.dense_limit, std::min(n_active, 4000));
  options.count = 32;
  const BeamModes modes = simulate_detail::beam_modes_through(beam, keep_Hz, options);
  const auto computed_Hz = modes.frequencies_Hz();
  std::vector<int> keep;
  for (std::size_t i = 0; i < computed_Hz.size(); ++i) {
    if (modes.kind[i] == BeamModeKind::Vertical && (keep.empty() || mode_within_cutoff(computed_Hz[i], keep_Hz))) {
      keep.push_back(static_cast<int>(i));
    }
  }
  const auto n = static_cast<Eigen::Index>(keep.size());
  phi.resize(n_active, n);
  omega.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const auto k = static_cast<std::size_t>(keep[static_cast<std::size_t>(j)]);
    phi.col(j) = modes.basis.shapes.col(static_cast<Eigen::Index>(k));
    omega(j) = modes.basis.omega_rad_per_s[k];
    f_Hz.push_back(omega(j) / two_pi);
  }
  if (!(omega(0) > 1e-9)) {
    throw std::invalid_argument(fmt::format("the beam's first vertical mode has f = {:.3g} Hz (a rigid-body mode): the "
                                            "train needs a supported beam",
                                            f_Hz.front()));
  }
  const double cutoff = spec.acceleration_cutoff_Hz;
  counted = 0;
  for (double f : f_Hz) counted += cutoff > 0.0 ? (mode_within_cutoff(f, cutoff) ? 1 : 0) : 1;
  damping = phi.transpose() * (beam.damping() * phi);
  // Per element: the modes on its local DOFs.
  for (int e = 0; e < static_cast<int>(beam.elements().size()); ++e) {
    const auto dofs = beam.element_active_dofs(e);
    Eigen::Matrix<double, 6, Eigen::Dynamic> rows = Eigen::MatrixXd::Zero(6, n);
    for (int l = 0; l < 6; ++l) {
      if (dofs[static_cast<std::size_t>(l)] >= 0) rows.row(l) = phi.row(dofs[static_cast<std::size_t>(l)]);
    }
    element_modes.push_back(rows);
  }
}

void ModalTrainModel::Impl::build_cars() {
  const std::vector<double> lead = leading_axles(-spec.lead_in_m, spec.cars);
  const double g = spec.gravity_m_per_s2;
  for (std::size_t c = 0; c < spec.cars.size(); ++c) {
    const RailcarParameters& p = spec.cars[c];
    Car car;
    CarMatrix stiffness;
    railcar_matrices(p, car.mass, stiffness, car.damping);
    // The static wheel loads (statically determinate: the body on its bogies by the lever rule,
    // each bogie on its two wheelsets, which stand symmetric about its centre).
    const double d = std::isnan(p.centre_of_mass_m) ? 0.5 * p.bogie_spacing_m : p.centre_of_mass_m;
    const double body_on[2] = {p.body_mass_kg * g * (p.bogie_spacing_m - d) / p.bogie_spacing_m,
                               p.body_mass_kg * g * d / p.bogie_spacing_m};
    const double wheel_x[4] = {lead[c], lead[c] - p.axle_spacing_m, lead[c] - p.bogie_spacing_m,
                               lead[c] - p.bogie_spacing_m - p.axle_spacing_m};
    for (int w = 0; w < 4; ++w) {
      Wheel wheel;
      wheel.x0 = wheel_x[w];
      wheel.car = c;
      wheel.dof = first_wheelset + w;
      wheel.static_N = 0.5 * (body_on[w / 2] + p.bogie_mass_kg * g) + p.wheelset_mass_kg * g;
      wheel.k = contact_stiffness_N_per_m(spec.contact, overlap_under_m(spec.contact, wheel.static_N));
      if (!(wheel.k > 0.0) || !std::isfinite(wheel.k)) {
        throw std::invalid_argument(fmt::format("car {} ('{}'): the wheel's contact has no finite stiffness under its "
                                                "static load of {:.6g} N",
                                                c + 1, p.name, wheel.static_N));
      }
      stiffness(wheel.dof, wheel.dof) += wheel.k;
      car.damping(wheel.dof, wheel.dof) += spec.contact_damping_N_s_per_m;
      hop_Hz = std::max(hop_Hz, std::sqrt(wheel.k / p.wheelset_mass_kg) / two_pi);
      wheels.push_back(wheel);
    }
    car.khat_inverse = stiffness;  // the effective matrix once the step is known
    cars.push_back(car);
  }
  const double front = wheels.front().x0;
  for (const Wheel& w : wheels) static_loads.push_back({front - w.x0, w.static_N});
  train_length = front - wheels.back().x0;
}

void ModalTrainModel::Impl::build_probes() {
  const BeamModel& beam = *spec.beam;
  const auto n = phi.cols();
  const auto P = static_cast<Eigen::Index>(spec.deck_x_m.size());
  // The residual flexibility of the modes left out, at each probe: r_p = K⁻¹ n_p − Φ Ω⁻² Φᵀ n_p.
  Eigen::MatrixXd loads = Eigen::MatrixXd::Zero(beam.active_dof_count(), P);
  for (Eigen::Index p = 0; p < P; ++p) beam.add_point_load(spec.deck_x_m[static_cast<std::size_t>(p)], 0.0, 1.0, 0.0, loads.col(p));
  const SpdSolver k_solver(beam.stiffness());
  Eigen::MatrixXd residual = k_solver.solve_block(loads);
  residual -= phi * (omega.array().square().inverse().matrix().asDiagonal() * (phi.transpose() * loads));
  for (int e = 0; e < static_cast<int>(beam.elements().size()); ++e) {
    const auto dofs = beam.element_active_dofs(e);
    Eigen::Matrix<double, 6, Eigen::Dynamic> rows = Eigen::MatrixXd::Zero(6, P);
    for (int l = 0; l < 6; ++l) {
      if (dofs[static_cast<std::size_t>(l)] >= 0) rows.row(l) = residual.row(dofs[static_cast<std::size_t>(l)]);
    }
    element_residual.push_back(rows);
  }
  Shape s;
  for (double x : spec.deck_x_m) {
    shape_at(x, s);
    probe_phi.push_back(s.phi);
    Eigen::VectorXd counted_phi = Eigen::VectorXd::Zero(n);
    counted_phi.head(counted) = s.phi.head(counted);
    probe_phi_counted.push_back(counted_phi);
  }
}

ModalTrainModel::ModalTrainModel(ModalTrainSpec spec) {
  auto impl = std::make_unique<Impl>();
  Impl& m = *impl;
  m.spec = std::move(spec);
  const ModalTrainSpec& s = m.spec;
  if (!s.beam) throw std::invalid_argument("a modal train run needs a beam");
  if (s.cars.empty()) throw std::invalid_argument("a modal train run needs at least one car");
  if (is_rigid(s.contact)) {
    throw std::invalid_argument("the modal train model needs compliant wheels (contact = \"hertz\" or \"linear\"), not "
                                "rigid ones");
  }
  if (!(s.lead_in_m > 0.0) || !(s.after_exit_s >= 0.0) || !(s.gravity_m_per_s2 > 0.0)) {
    throw std::invalid_argument("a modal train run needs lead_in_m > 0, after_exit_s >= 0 and gravity > 0");
  }
  m.length_L = s.beam->length_m();
  for (double x : s.deck_x_m) {
    if (!(x >= 0.0 && x <= m.length_L)) {
      throw std::invalid_argument(fmt::format("deck point x = {} m is outside the beam [0, {}] m", x, m.length_L));
    }
  }
  m.build_cars();
  const double hop = s.vehicle_dynamics ? m.hop_Hz : 0.0;
  const double keep_Hz = s.mode_cutoff_Hz > 0.0 ? std::max(s.mode_cutoff_Hz, s.acceleration_cutoff_Hz)
                                                : std::max(2.0 * s.acceleration_cutoff_Hz, 1.5 * hop);
  m.build_modes(keep_Hz > 0.0 ? keep_Hz : std::numeric_limits<double>::infinity());
  m.build_probes();
  // The step resolves the highest mode the acceleration counts and the wheel hop.
  const double f_step = std::max(m.f_Hz[static_cast<std::size_t>(std::max(m.counted, 1) - 1)], hop);
  m.dt = s.time_step_s > 0.0 ? s.time_step_s : 1.0 / (steps_per_period * f_step);
  m.a0 = 1.0 / (newmark_beta * m.dt * m.dt);
  m.a1 = newmark_gamma / (newmark_beta * m.dt);
  m.beam_khat = m.a1 * m.damping;
  m.beam_khat.diagonal() += (m.omega.array().square() + m.a0).matrix();
  m.beam_khat_lu.compute(m.beam_khat);
  for (Impl::Car& car : m.cars) {
    CarMatrix khat = car.khat_inverse + m.a0 * CarMatrix(car.mass.asDiagonal()) + m.a1 * car.damping;
    car.khat_inverse = khat.inverse();  // symmetric positive definite, dominated by a₀ M: well conditioned
  }
  for (Impl::Wheel& w : m.wheels) w.khat = w.k + m.a1 * s.contact_damping_N_s_per_m;
  impl_ = std::move(impl);
}

ModalTrainModel::~ModalTrainModel() = default;
ModalTrainModel::ModalTrainModel(ModalTrainModel&&) noexcept = default;
ModalTrainModel& ModalTrainModel::operator=(ModalTrainModel&&) noexcept = default;

const ModalTrainSpec& ModalTrainModel::spec() const { return impl_->spec; }
const std::vector<TrainAxle>& ModalTrainModel::static_axle_loads() const { return impl_->static_loads; }
double ModalTrainModel::length_m() const { return impl_->train_length; }
double ModalTrainModel::time_step_s() const { return impl_->dt; }
int ModalTrainModel::modes_kept() const { return static_cast<int>(impl_->phi.cols()); }
int ModalTrainModel::modes_counted() const { return impl_->counted; }
const std::vector<double>& ModalTrainModel::mode_frequencies_Hz() const { return impl_->f_Hz; }
double ModalTrainModel::highest_wheel_hop_Hz() const { return impl_->hop_Hz; }

long ModalTrainModel::steps_at(double v) const {
  const Impl& m = *impl_;
  const double t_end = (m.length_L + m.spec.lead_in_m + m.train_length) / v + m.spec.after_exit_s;
  return static_cast<long>(std::ceil(t_end / m.dt - 1e-9));
}

ModalTrainResult ModalTrainModel::run(double v, const std::atomic<bool>* stop) const {
  if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument(fmt::format("a modal train run needs a speed > 0, not {}", v));
  const Impl& m = *impl_;
  const ModalTrainSpec& s = m.spec;
  const bool dynamics = s.vehicle_dynamics;
  const double dt = m.dt, a0 = m.a0, a1 = m.a1, c_contact = s.contact_damping_N_s_per_m;
  const double pred_a = dt * dt * (0.5 - newmark_beta), pred_v = dt * (1.0 - newmark_gamma);
  const auto n = m.phi.cols();
  const std::size_t n_cars = m.cars.size(), n_probes = s.deck_x_m.size();
  ModalTrainResult out;
  out.min_contact_force_N = std::numeric_limits<double>::infinity();
  // State: beam modes and cars (columns), displacement, velocity, acceleration.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n), vq = q, aq = q, qt(n), vqt(n), rhs(n);
  Eigen::Matrix<double, car_dofs, Eigen::Dynamic> z = Eigen::MatrixXd::Zero(car_dofs, static_cast<Eigen::Index>(n_cars));
  Eigen::Matrix<double, car_dofs, Eigen::Dynamic> vz = z, az = z, zt = z, vzt = z, zstar = z, force = z;
  Eigen::MatrixXd S(n, n);
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(n);
  // Per wheel on the deck at this step: its shape, A_j = k̂ φ + c v φ', b_j, and N_j.
  std::vector<Impl::Shape> shape(m.wheels.size());
  std::vector<Eigen::VectorXd> A(m.wheels.size(), Eigen::VectorXd::Zero(n));
  std::vector<double> b(m.wheels.size(), 0.0);
  std::vector<char> on_deck(m.wheels.size(), 0);
  std::vector<double> N(m.wheels.size(), 0.0);
  std::vector<char> started(n_cars, 0);  // a wheel of the car has reached the deck
  std::vector<PeakTracker> defl(n_probes), acc(n_probes), body(n_cars);
  Eigen::VectorXd coupled(n);
  const long steps = steps_at(v);
  for (long step = 1; step <= steps; ++step) {
    if (stop != nullptr && step % stop_poll_steps == 0 && stop->load()) {
      out.status = ModalTrainStatus::Interrupted;
      out.message = "interrupted";
      break;
    }
    const double t = static_cast<double>(step) * dt;
    // Newmark's predictors.
    qt = q + dt * vq + pred_a * aq;
    vqt = vq + pred_v * aq;
    rhs = a0 * qt + m.damping * (a1 * qt - vqt);
    S = m.beam_khat;
    bool any_on_deck = false;
    for (std::size_t j = 0; j < m.wheels.size(); ++j) {
      const double x = m.wheels[j].x0 + v * t;
      on_deck[j] = x >= 0.0 && x <= m.length_L;
      if (on_deck[j]) {
        m.shape_at(x, shape[j]);
        any_on_deck = true;
      }
    }
    if (dynamics) {
      zt = z + dt * vz + pred_a * az;
      vzt = vz + pred_v * az;
      for (std::size_t c = 0; c < n_cars; ++c) {
        const auto k = static_cast<Eigen::Index>(c);
        // A car none of whose wheels has reached the deck stands at rest in its equilibrium on the
        // approach: its state is exactly 0 and stays so (nothing to compute).
        if (!started[c]) {
          for (std::size_t i = wheels_per_car * c; i < wheels_per_car * (c + 1); ++i) started[c] = started[c] || on_deck[i];
          if (!started[c]) continue;
        }
        const CarVector r = m.cars[c].mass.cwiseProduct(a0 * zt.col(k)) + m.cars[c].damping * (a1 * zt.col(k) - vzt.col(k));
        zstar.col(k).noalias() = m.cars[c].khat_inverse * r;
      }
      for (std::size_t j = 0; j < m.wheels.size(); ++j) {
        if (!on_deck[j]) continue;
        A[j] = m.wheels[j].khat * shape[j].phi + (c_contact * v) * shape[j].slope;
        b[j] = c_contact * shape[j].phi.dot(vqt - a1 * qt);
      }
      for (std::size_t j = 0; j < m.wheels.size(); ++j) {
        if (!on_deck[j]) continue;
        const Impl::Wheel& w = m.wheels[j];
        const auto k = static_cast<Eigen::Index>(w.car);
        const double d = c_contact * (vzt(w.dof, k) - a1 * zt(w.dof, k));
        S.noalias() += shape[j].phi * A[j].transpose();
        rhs -= (w.static_N + b[j] - d) * shape[j].phi;
        // Through its car: y_j = y*_j + Σ_{j' of the car on the deck} H(j, j') (A_j'ᵀ q + b_j').
        coupled.setZero();
        double known = zstar(w.dof, k);
        for (std::size_t i = wheels_per_car * w.car; i < wheels_per_car * (w.car + 1); ++i) {
          if (!on_deck[i]) continue;
          const double h = m.cars[w.car].khat_inverse(w.dof, m.wheels[i].dof);
          coupled += h * A[i];
          known += h * b[i];
        }
        S.noalias() -= (w.khat * shape[j].phi) * coupled.transpose();
        rhs += (w.khat * known) * shape[j].phi;
      }
    } else {
      for (std::size_t j = 0; j < m.wheels.size(); ++j) {
        if (on_deck[j]) rhs -= m.wheels[j].static_N * shape[j].phi;
      }
    }
    if (any_on_deck) {
      lu.compute(S);
      q = lu.solve(rhs);
    } else {
      q = m.beam_khat_lu.solve(rhs);
    }
    aq = a0 * (q - qt);
    vq = vqt + (newmark_gamma * dt) * aq;
    if (dynamics) {
      force.setZero();
      for (std::size_t j = 0; j < m.wheels.size(); ++j) {
        if (on_deck[j]) force(m.wheels[j].dof, static_cast<Eigen::Index>(m.wheels[j].car)) = A[j].dot(q) + b[j];
      }
      for (std::size_t c = 0; c < n_cars; ++c) {
        if (!started[c]) continue;
        const auto k = static_cast<Eigen::Index>(c);
        z.col(k) = zstar.col(k) + m.cars[c].khat_inverse.rightCols<4>() * force.col(k).tail<4>();
      }
      az = a0 * (z - zt);
      vz = vzt + (newmark_gamma * dt) * az;
    }
    // The wheel forces (pressing +), the deflection with its static correction, the peaks.
    for (std::size_t j = 0; j < m.wheels.size(); ++j) {
      const Impl::Wheel& wh = m.wheels[j];
      N[j] = wh.static_N;
      if (!dynamics) continue;
      const auto k = static_cast<Eigen::Index>(wh.car);
      double u = 0.0, u_rate = 0.0;  // the road's rise under the wheel: the deck's, or rigid ground
      if (on_deck[j]) {
        u = shape[j].phi.dot(q);
        u_rate = shape[j].phi.dot(vq) + v * shape[j].slope.dot(q);
      }
      N[j] += wh.k * (u - z(wh.dof, k)) + c_contact * (u_rate - vz(wh.dof, k));
      if (!(N[j] > 0.0) && out.status == ModalTrainStatus::Ok) {
        out.status = ModalTrainStatus::ContactLost;
        out.message = fmt::format("car {} wheelset {} at x = {:.4g} m, t = {:.6g} s: its contact force fell to {:.4g} N "
                                  "(the wheel would lift off; the linear model holds the contact)",
                                  wh.car + 1, wh.dof - first_wheelset + 1, wh.x0 + v * t, t, N[j]);
      }
    }
    for (double force_N : N) out.min_contact_force_N = std::min(out.min_contact_force_N, force_N);
    for (std::size_t p = 0; p < n_probes; ++p) {
      double w = m.probe_phi[p].dot(q);
      for (std::size_t j = 0; j < m.wheels.size(); ++j) {
        // A downward N is an upward −N on the beam.
        if (on_deck[j]) w -= N[j] * m.element_residual[static_cast<std::size_t>(shape[j].element)].col(static_cast<Eigen::Index>(p)).dot(shape[j].n_w);
      }
      defl[p].add(w);
      acc[p].add(m.probe_phi_counted[p].dot(aq));
    }
    if (dynamics) {
      for (std::size_t c = 0; c < n_cars; ++c) body[c].add(az(0, static_cast<Eigen::Index>(c)));
    }
    out.steps = step;
    if (out.status != ModalTrainStatus::Ok) break;
  }
  for (std::size_t p = 0; p < n_probes; ++p) {
    out.deflection_m.push_back(defl[p].peak());
    out.acceleration_m_per_s2.push_back(acc[p].peak());
  }
  for (std::size_t c = 0; c < n_cars; ++c) out.body_acceleration_m_per_s2.push_back(dynamics ? body[c].peak() : 0.0);
  return out;
}

}  // namespace vbi
