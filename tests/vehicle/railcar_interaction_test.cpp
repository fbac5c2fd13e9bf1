// A railway car ([[vehicles]] type = "railcar") crossing a simply supported beam, against
// references that share none of vbi's railcar code:
//
//   1. an independent modal solution written here: the beam by its sine modes (closed-form ωₙ,
//      mass-normalised shapes), the car as the textbook 10-DOF linear model (body and bogies
//      bounce and pitch, wheelsets bounce), each wheelset on a linear contact spring to the
//      beam, integrated by the average-acceleration Newmark rule with a fixed small step;
//   2. the limit of a very stiff suspension: the car's four axles as independent moving masses
//      (one-body vbi vehicles, each its own wheel) when its pitch inertias are those of point
//      masses at the axles;
//   3. the limit of a very soft secondary suspension: the body's weight as dead load on the
//      bogies (two vbi half cars, the bogies, each pressed by a constant force at its centre).
//
// The car is an ICE 3 intermediate car (cases/trains/ice3.toml: Goicolea 2014 via TTB-2D) on
// the 20 m deck of cases/rail_ss_20m.toml (EI = 8.0e10 N m², 25 t/m, f₁ = 7.02 Hz) at 300 km/h.
// The wheels roll on a linear contact spring of 1e9 N/m (the tangent stiffness of a Hertz
// wheel of that load is 1.4e9 N/m; a rail pad is softer). The car starts in static equilibrium
// on the rigid approach, its leading axle 0.52 m before the bridge: vbi's static start then
// leaves the beam undeformed and every spring at its static load (gravity is balanced; the
// beam's own weight is not in its deflection), and so starts the reference, whose coordinates
// are deviations from that state, zero at t = 0. vbi hangs each wheelset from its bogie, and each
// bogie from the body, by horizontal links at the centres' common height, so that no pitch drags
// a body along x: its linearisation is the textbook model (tests/vehicle/builders_test.cpp).
//
// Run time (release): 4–6 s, nearly all of it vbi's seven runs.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "vbi/case/load_case.hpp"
#include "vbi/simulate/vehicle_bridge_system.hpp"

namespace vbi {
namespace {

constexpr double g = 9.80665;
constexpr double pi = std::numbers::pi;

// ---- the car, the beam, the crossing --------------------------------------------------------

// ICE 3 intermediate car C2 (cases/trains/ice3.toml).
struct Car {
  double body_mass = 47800.0, body_pitch_inertia = 1957888.0;
  double bogie_mass = 3500.0, bogie_pitch_inertia = 1715.0;
  double wheelset_mass = 1800.0;
  double bogie_spacing = 17.375, axle_spacing = 2.5;
  double primary_stiffness = 2400e3, primary_damping = 20e3;
  double secondary_stiffness = 700e3, secondary_damping = 40e3;
  /// Each axle's static load (symmetric car).
  [[nodiscard]] double axle_load() const { return (body_mass / 4 + bogie_mass / 2 + wheelset_mass) * g; }
};

struct Beam {
  double L = 20.0, EI = 8.0e10, m = 25000.0;
  // Rayleigh damping, 1 % in modes 1 and 2 (closed-form ω₁, ω₂), given to vbi as alpha, beta so
  // that both models have C = α M + β K exactly.
  [[nodiscard]] double omega(int n) const { return std::pow(n * pi / L, 2) * std::sqrt(EI / m); }
  [[nodiscard]] double alpha() const { return 2 * 0.01 * omega(1) * omega(2) / (omega(1) + omega(2)); }
  [[nodiscard]] double beta() const { return 2 * 0.01 / (omega(1) + omega(2)); }
};

constexpr double speed = 300.0 / 3.6;  // m/s
// m, the leading axle at t = 0. Not -0.5 m: the leading axles would then leave the deck at
// 0.246 s and 0.276 s, on samples of the history, where the contact damper's force jumps (the
// deck's end slope times v times c), and a sample takes the value before or after the exit by
// the rounding of the located exit: two models that agree to 2 % everywhere else differed by
// 28 % of the dynamic part there.
constexpr double lead_start = -0.52;
constexpr double contact_stiffness = 1e9;
constexpr double t_end = 0.55;     // s: the last axle leaves at 0.485 s
constexpr double interval = 1e-3;  // s, the history's sampling

// ---- the independent reference: sine modes and a linear vehicle -----------------------------

// A linear vehicle in deviations from its static equilibrium on rigid ground:
// M ü + C u̇ + K u = Σ_j e_{wheel j} f_j, f_j the change of wheel j's contact force
// N_j = N0_j + k_c (w(x_j) − u_{wheel j}) (w = 0 off the beam), which loads the beam with −N_j.
struct LinearVehicle {
  Eigen::MatrixXd M, C, K;
  std::vector<int> wheel_dof;
  std::vector<double> wheel_offset;  ///< x behind the leading axle (≤ 0)
  std::vector<double> static_load;   ///< N0_j
  int body_dof = 0;                  ///< the coordinate whose acceleration is reported
};

// The 10-DOF railcar: [y_c, θ_c, y_b1, θ_b1, y_b2, θ_b2, y_w1 … y_w4], front (+x) first; θ
// counter-clockwise, so that a point a ahead of a centre rises by a θ. Secondary per bogie k
// between the body's point above the bogie centre (a_k = ±S/2) and the bogie centre; primary
// per wheelset between the bogie's point above it (±s/2) and the wheelset.
LinearVehicle railcar_model(const Car& c) {
  LinearVehicle v;
  const int n = 10;
  v.M = Eigen::MatrixXd::Zero(n, n);
  v.M.diagonal() << c.body_mass, c.body_pitch_inertia, c.bogie_mass, c.bogie_pitch_inertia, c.bogie_mass,
      c.bogie_pitch_inertia, c.wheelset_mass, c.wheelset_mass, c.wheelset_mass, c.wheelset_mass;
  v.K = Eigen::MatrixXd::Zero(n, n);
  v.C = Eigen::MatrixXd::Zero(n, n);
  const double S = c.bogie_spacing, s = c.axle_spacing;
  for (int k = 0; k < 2; ++k) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
    e[0] = 1.0;
    e[1] = k == 0 ? S / 2 : -S / 2;
    e[2 + 2 * k] = -1.0;
    v.K += c.secondary_stiffness * e * e.transpose();
    v.C += c.secondary_damping * e * e.transpose();
  }
  for (int j = 0; j < 4; ++j) {
    const int k = j / 2;
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
    e[2 + 2 * k] = 1.0;
    e[3 + 2 * k] = j % 2 == 0 ? s / 2 : -s / 2;
    e[6 + j] = -1.0;
    v.K += c.primary_stiffness * e * e.transpose();
    v.C += c.primary_damping * e * e.transpose();
  }
  v.wheel_dof = {6, 7, 8, 9};
  v.wheel_offset = {0.0, -s, -S, -S - s};
  v.static_load.assign(4, c.axle_load());
  v.body_dof = 0;
  return v;
}

struct History {
  std::vector<double> t, w_mid, a_mid, a_body;
  std::vector<std::vector<double>> contact;  ///< per wheel N_j(t)
};

// Newmark's average-acceleration rule (trapezoidal, second order, unconditionally stable: the
// Rayleigh-damped high modes are stiff) with the contact forces condensed: at each step the
// vehicle's and the beam's accelerations are affine in the four contact-force changes f, and
// the contact law f = k_c (w − u) closes the 4×4 system. Every step is exact for the contact
// positions at its end (the load path is sampled at dt).
History modal_crossing(const LinearVehicle& v, const Beam& beam, int modes, double dt) {
  const int nv = static_cast<int>(v.M.rows());
  const int W = static_cast<int>(v.wheel_dof.size());
  const double b = dt * dt / 4;
  Eigen::VectorXd omega2(modes), c2(modes), D(modes), mid(modes);
  const double norm = std::sqrt(2.0 / (beam.m * beam.L));  // mass-normalised sine shapes
  for (int n = 0; n < modes; ++n) {
    const double w = beam.omega(n + 1);
    omega2[n] = w * w;
    c2[n] = beam.alpha() + beam.beta() * w * w;  // 2 ζₙ ωₙ
    D[n] = 1.0 + dt / 2 * c2[n] + b * omega2[n];
    mid[n] = norm * std::sin((n + 1) * pi / 2);
  }
  const Eigen::MatrixXd Av = v.M + dt / 2 * v.C + b * v.K;
  const Eigen::MatrixXd Avi = Av.inverse();
  Eigen::MatrixXd AviE(nv, W), Pv(W, W);
  for (int j = 0; j < W; ++j) AviE.col(j) = Avi.col(v.wheel_dof[static_cast<std::size_t>(j)]);
  for (int i = 0; i < W; ++i) {
    for (int j = 0; j < W; ++j) Pv(i, j) = b * AviE(v.wheel_dof[static_cast<std::size_t>(i)], j);
  }
  const Eigen::VectorXd N0 = Eigen::Map<const Eigen::VectorXd>(v.static_load.data(), W);

  Eigen::VectorXd u = Eigen::VectorXd::Zero(nv), ud = u, ua = u;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(modes), qd = q, qa = q;
  Eigen::MatrixXd Phi(modes, W);
  History h;
  h.contact.resize(static_cast<std::size_t>(W));
  auto record = [&](double t, const Eigen::VectorXd& f) {
    h.t.push_back(t);
    h.w_mid.push_back(mid.dot(q));
    h.a_mid.push_back(mid.dot(qa));
    h.a_body.push_back(ua[v.body_dof]);
    for (int j = 0; j < W; ++j) h.contact[static_cast<std::size_t>(j)].push_back(N0[j] + f[j]);
  };
  record(0.0, Eigen::VectorXd::Zero(W));
  const long steps = std::lround(t_end / dt), every = std::lround(interval / dt);
  for (long step = 1; step <= steps; ++step) {
    const double t = static_cast<double>(step) * dt;
    Phi.setZero();
    for (int j = 0; j < W; ++j) {
      const double x = lead_start + speed * t + v.wheel_offset[static_cast<std::size_t>(j)];
      if (x < 0.0 || x > beam.L) continue;
      // sin(nθ) by the recurrence sin((n+1)θ) = 2 cos θ sin(nθ) − sin((n−1)θ)
      const double th = pi * x / beam.L, c = 2 * std::cos(th);
      double s_prev = 0.0, s = std::sin(th);
      for (int n = 0; n < modes; ++n) {
        Phi(n, j) = norm * s;
        const double next = c * s - s_prev;
        s_prev = s;
        s = next;
      }
    }
    const Eigen::VectorXd up = u + dt * ud + b * ua, vp = ud + dt / 2 * ua;
    const Eigen::VectorXd qp = q + dt * qd + b * qa, qvp = qd + dt / 2 * qa;
    const Eigen::VectorXd av0 = Avi * (-v.C * vp - v.K * up);
    const Eigen::VectorXd ab0 =
        ((-c2.cwiseProduct(qvp) - omega2.cwiseProduct(qp)) - Phi * N0).cwiseQuotient(D);
    Eigen::VectorXd gap(W);  // w̄ − ū: the overlap change if f = 0
    const Eigen::VectorXd qbar = qp + b * ab0;
    for (int j = 0; j < W; ++j) {
      const int dof = v.wheel_dof[static_cast<std::size_t>(j)];
      gap[j] = Phi.col(j).dot(qbar) - (up[dof] + b * av0[dof]);
    }
    const Eigen::MatrixXd PhiD = D.cwiseInverse().asDiagonal() * Phi;
    Eigen::MatrixXd A = b * Phi.transpose() * PhiD + Pv;
    A.diagonal().array() += 1.0 / contact_stiffness;
    const Eigen::VectorXd f = A.partialPivLu().solve(gap);
    ua = av0 + AviE * f;
    qa = ab0 - PhiD * f;
    u = up + b * ua;
    ud = vp + dt / 2 * ua;
    q = qp + b * qa;
    qd = qvp + dt / 2 * qa;
    if (step % every == 0) record(t, f);
  }
  return h;
}

// ---- vbi's runs --------------------------------------------------------------------------------

// A run's history: its columns and rows.
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  /// The column of probe `name` (its value, not its _daf).
  [[nodiscard]] std::vector<double> probe(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      const bool unit = columns[i] == name + "_m" || columns[i] == name + "_m_per_s2" || columns[i] == name + "_N";
      if (unit) {
        std::vector<double> out;
        for (const auto& r : rows) out.push_back(r[i]);
        return out;
      }
    }
    ADD_FAILURE() << "no column for probe " << name;
    return {};
  }
};

class Collect final : public HistorySink {
 public:
  explicit Collect(Table& table) : table_(table) {}
  void begin(const std::vector<std::string>& c) override { table_.columns = c; }
  void row(const std::vector<double>& r) override { table_.rows.push_back(r); }

 private:
  Table& table_;
};

// The deck as Hermite beam elements (consistent mass, no rotary inertia: Bernoulli–Euler, as the
// sine modes), BDF at rtol = atol = 1e-7 (atol relative to the deflection scale), the history
// sampled every millisecond.
std::string beam_case(int elements) {
  const Beam beam;
  return fmt::format(R"(
[beam]
elements_per_span = {}
supports = ["pinned", "roller"]

[beam.section]
EI = "8.0e10 N m^2"
E = "35 GPa"
A = "8 m^2"
mass_per_length = "25000 kg/m"

[[beam.spans]]
length = "20 m"

[beam.damping]
alpha = {:.17g}
beta = {:.17g}

[integrator]
method = "bdf"
rtol = 1e-7
atol = 1e-7

[output]
t_end = "{} s"
interval = "{} s"

[[probes]]
name = "midspan"
x = "10 m"
[[probes]]
name = "midspan_acc"
quantity = "acceleration"
x = "10 m"
)",
                     elements, beam.alpha(), beam.beta(), t_end, interval);
}

/// Every wheel's keys: the linear contact spring, with `damping` (N s/m) in parallel.
std::string wheel_keys(double damping) {
  return fmt::format("radius = \"0.46 m\"\ncontact = \"linear\"\nstiffness = \"{:.17g} N/m\"\n"
                     "damping = \"{:.17g} N s/m\"\n",
                     contact_stiffness, damping);
}

std::string railcar_vehicle(const Car& c, double contact_damping = 0.0) {
  return fmt::format(R"(
[[vehicles]]
name = "coach"
type = "railcar"
start = "{} m"
speed = "{:.17g} m/s"
{}body_mass = "{:.17g} kg"
body_pitch_inertia = "{:.17g} kg m^2"
bogie_mass = "{:.17g} kg"
bogie_pitch_inertia = "{:.17g} kg m^2"
wheelset_mass = "{:.17g} kg"
bogie_spacing = "{:.17g} m"
axle_spacing = "{:.17g} m"
primary_stiffness = "{:.17g} N/m"
primary_damping = "{:.17g} N s/m"
secondary_stiffness = "{:.17g} N/m"
secondary_damping = "{:.17g} N s/m"
)",
                     lead_start, speed, wheel_keys(contact_damping), c.body_mass, c.body_pitch_inertia, c.bogie_mass,
                     c.bogie_pitch_inertia, c.wheelset_mass, c.bogie_spacing, c.axle_spacing, c.primary_stiffness,
                     c.primary_damping, c.secondary_stiffness, c.secondary_damping);
}

// The body's vertical acceleration and the four contact forces N1 … N4 (front to rear).
std::string railcar_probes() {
  std::string text = "[[probes]]\nname = \"body_acc\"\nquantity = \"ay\"\nvehicle = \"coach\"\nbody = \"body\"\n";
  for (int j = 1; j <= 4; ++j) {
    text += fmt::format(
        "[[probes]]\nname = \"N{}\"\nquantity = \"contact_force\"\nvehicle = \"coach\"\nwheel = \"wheelset{}\"\n", j, j);
  }
  return text;
}

struct VbiRun {
  Table history;
  RunSummary summary;
  [[nodiscard]] std::vector<double> contact(int j) const { return history.probe(fmt::format("N{}", j + 1)); }
};

VbiRun run_case(const std::string& text, void (*edit)(CaseSpec&) = nullptr) {
  CaseSpec spec = load_case_from_string(text, "railcar.toml");
  if (edit) edit(spec);
  const auto beam = std::make_shared<const BeamModel>(BeamModel::build(spec.beam));
  VbiRun r;
  Collect sink(r.history);
  r.summary = run_vehicle_simulation(make_vehicle_simulation(spec, beam), &sink);
  EXPECT_EQ(r.summary.status, RunStatus::Ok) << r.summary.message;
  EXPECT_EQ(r.history.rows.size(), static_cast<std::size_t>(std::lround(t_end / interval)) + 1);
  return r;
}

double peak(const std::vector<double>& x) {
  double p = 0.0;
  for (double v : x) p = std::max(p, std::abs(v));
  return p;
}

/// max_k |a_k − b_k| over the samples of both (the same times: 0, interval, …, t_end).
double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double d = 0.0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) d = std::max(d, std::abs(a[k] - b[k]));
  return d;
}

/// max |a − b| / max |b|.
double relative_to_peak(const std::vector<double>& a, const std::vector<double>& b) {
  return max_difference(a, b) / peak(b);
}

/// The dynamic part of a contact force: max |N − N₀|.
double dynamic_amplitude(const std::vector<double>& N, double N0) {
  double p = 0.0;
  for (double v : N) p = std::max(p, std::abs(v - N0));
  return p;
}

// Four one-body vehicles at the car's axles, each a mass `mass` that is its own wheel on the
// contact spring (its spin, 1 kg m², is free and carries nothing).
std::string axle_masses(const Car& c, double mass, double contact_damping) {
  const double offsets[4] = {0.0, -c.axle_spacing, -c.bogie_spacing, -c.bogie_spacing - c.axle_spacing};
  std::string text;
  for (int j = 0; j < 4; ++j) {
    text += fmt::format(R"(
[[vehicles]]
name = "axle{0}"
start = "{1:.17g} m"
speed = "{2:.17g} m/s"
[[vehicles.bodies]]
name = "mass"
mass = "{3:.17g} kg"
inertia = "1 kg m^2"
x = "0 m"
y = "0.46 m"
[[vehicles.wheels]]
body = "mass"
{4}[[probes]]
name = "N{0}"
quantity = "contact_force"
vehicle = "axle{0}"
wheel = "mass"
)",
                        j + 1, lead_start + offsets[j], speed, mass, wheel_keys(contact_damping));
  }
  return text;
}

// The car's two bogies without the body, each as a half car (the bogie frame its body, the
// wheelsets its unsprung masses on the primary suspension), named front and rear, with the
// probes N1 … N4 of railcar_probes().
std::string bogies_as_half_cars(const Car& c) {
  std::string text;
  const char* names[2] = {"front", "rear"};
  for (int k = 0; k < 2; ++k) {
    text += fmt::format(R"(
[[vehicles]]
name = "{}"
type = "half_car"
start = "{:.17g} m"
speed = "{:.17g} m/s"
{}body_mass = "{:.17g} kg"
body_pitch_inertia = "{:.17g} kg m^2"
wheelbase = "{:.17g} m"
centre_of_mass = "{:.17g} m"
unsprung_mass = "{:.17g} kg"
suspension_stiffness = "{:.17g} N/m"
suspension_damping = "{:.17g} N s/m"
)",
                        names[k], lead_start - k * c.bogie_spacing, speed, wheel_keys(0.0), c.bogie_mass,
                        c.bogie_pitch_inertia, c.axle_spacing, c.axle_spacing / 2, c.wheelset_mass,
                        c.primary_stiffness, c.primary_damping);
  }
  for (int j = 0; j < 4; ++j) {
    text += fmt::format("[[probes]]\nname = \"N{}\"\nquantity = \"contact_force\"\nvehicle = \"{}\"\nwheel = \"{}\"\n",
                        j + 1, names[j / 2], j % 2 == 0 ? "front_axle" : "rear_axle");
  }
  return text;
}

// Presses each half car of bogies_as_half_cars() with half the car body's weight, a constant
// vertical force at its centre (the bogie centre), and gives it the geometry of a builder that
// knew that load: the primary springs' free lengths carry it (each spring of a pair, k/2, half
// of the axle's share) and every centre sits lower by the wheel's extra overlap. Without the
// free lengths the static start finds the load 49 mm further down the 0.5 m spring pairs: the
// links tilt and the pairs are no longer symmetric, which gives the bogie a pitch stiffness of
// its own (Σ F Δy, builders.cpp) and moved the contact forces by 100 N, 2 % of their dynamic part.
void press_half_cars(CaseSpec& spec) {
  const double per_bogie = Car{}.body_mass * g / 2, per_axle = per_bogie / 2;
  for (VehicleSpec& v : spec.vehicles->vehicles) {
    v.model.forces.applied_forces.push_back({"body_weight", 0, mbd::Vec2::Zero(), mbd::Vec2(0.0, -per_bogie)});
    for (mbd::SpringDamperActuator& s : v.model.forces.springs) {
      const double extra = (per_axle / 2) / s.stiffness_N_per_m;
      if (s.name.ends_with("_top")) s.free_length_m += extra;     // in compression
      if (s.name.ends_with("_bottom")) s.free_length_m -= extra;  // in tension
    }
    for (std::size_t b = 0; b < v.model.bodies.size(); ++b) {
      const auto y = mbd::coordinate_index(static_cast<mbd::BodyIndex>(b), mbd::Coordinate::Y);
      v.initial.q[y] -= per_axle / contact_stiffness;
    }
  }
}

// ---- the tests ---------------------------------------------------------------------------------

// The ICE 3 car over the 20 m deck at 300 km/h against the independent modal solution: the
// mid-span deflection and acceleration and the body's vertical acceleration within 1 % of their
// peaks, the contact forces within 1 % of their dynamic part.
TEST(RailcarInteraction, RailcarCrossingSimplySupportedBeamMatchesIndependentModalSolution) {
  const Car car;
  const Beam beam;
  const LinearVehicle model = railcar_model(car);
  // The reference with 100 modes (to 4.9 kHz) and a step of 10 µs. Against 200 modes at 5 µs it
  // is within 1e-7 (deflection), 2.7e-4 (mid-span acceleration) and 3e-7 (body) of the peaks;
  // the coarse one below (50 modes, 20 µs) shows it here, within 0.2 %.
  const History ref = modal_crossing(model, beam, 100, 1e-5);
  const History coarse = modal_crossing(model, beam, 50, 2e-5);
  EXPECT_LT(relative_to_peak(coarse.w_mid, ref.w_mid), 2e-3);
  EXPECT_LT(relative_to_peak(coarse.a_mid, ref.a_mid), 2e-3);
  EXPECT_LT(relative_to_peak(coarse.a_body, ref.a_body), 2e-3);
  // The reference's contact springs are bilateral, vbi's unilateral: the same while every wheel
  // stays pressed (the least force is 1.47e5 N of the 1.52e5 N static load).
  for (const auto& N : ref.contact) EXPECT_GT(*std::min_element(N.begin(), N.end()), 0.5 * car.axle_load());

  // vbi with 20 elements (1 m): against the 200-mode reference within 3e-6 (deflection), 1.4e-3
  // (mid-span acceleration) and 1e-5 (body) of the peaks; 40 elements at rtol 1e-9 within 2e-7,
  // 3e-4 and 1.3e-6. Both sides are converged to 0.15 % or better.
  const VbiRun run = run_case(beam_case(20) + railcar_vehicle(car) + railcar_probes());
  const double dw = relative_to_peak(run.history.probe("midspan"), ref.w_mid);
  const double da = relative_to_peak(run.history.probe("midspan_acc"), ref.a_mid);
  const double db = relative_to_peak(run.history.probe("body_acc"), ref.a_body);
  // 1 %: what an independent model is asked to show. Measured: 3e-6, 1.4e-3 and 1e-5. It fails for
  // a model that differs in a parameter by 10 %: the primary or secondary stiffness or the
  // secondary damping (the body's acceleration by 5–7 %), the wheelset mass (the deflection by
  // 1.2 %, the mid-span acceleration by 10 %).
  EXPECT_LT(dw, 1e-2) << "mid-span deflection, peak " << peak(ref.w_mid) << " m";
  EXPECT_LT(da, 1e-2) << "mid-span acceleration, peak " << peak(ref.a_mid) << " m/s²";
  EXPECT_LT(db, 1e-2) << "body acceleration, peak " << peak(ref.a_body) << " m/s²";
  for (int j = 0; j < 4; ++j) {
    const auto& N = ref.contact[static_cast<std::size_t>(j)];
    const std::vector<double> Nv = run.contact(j);
    ASSERT_FALSE(Nv.empty());
    // The static wheel load at rest on the approach: the lever rule, to rounding.
    EXPECT_NEAR(Nv.front(), car.axle_load(), 1e-9 * car.axle_load()) << "wheelset" << j + 1;
    // Measured: 11–16 N of a dynamic part of 3.9–5.2 kN (0.3 %).
    EXPECT_LT(max_difference(Nv, N), 1e-2 * dynamic_amplitude(N, car.axle_load())) << "wheelset" << j + 1;
  }
  RecordProperty("deflection_error", fmt::format("{:.2e}", dw));
  RecordProperty("acceleration_error", fmt::format("{:.2e}", da));
  RecordProperty("body_acceleration_error", fmt::format("{:.2e}", db));
}

// A car whose primary and secondary springs are 1e5 times the ICE 3's (2.4e11 and 7e10 N/m,
// 240 and 70 times the contact spring; dampers scaled by √1e5, the same damping ratios) is rigid
// above its wheels. Rigid, it has four coordinates, one per axle, and when its pitch inertias
// are those of point masses (the body's m_c S²/4, two halves over the bogie centres; each bogie's
// (m_b + m_c/2) s²/4, since the body's half rides on the bogie centre and does not pitch with it)
// its kinetic energy is that of four independent masses m_w + m_b/2 + m_c/4 at the axles, exactly:
// the beam then sees four moving masses on their contact springs. With the real pitch inertias it
// does not (measured: 1.4 % in deflection, 16 % in mid-span acceleration).
//
// The contact springs carry a damper (1e6 N s/m, 13 % of critical for an axle's share of the
// car): undamped, each axle's bounce on its contact spring (40 Hz) rings after every entry and
// exit, and its frequency differs between the stiff car and the masses by O(k_c / k_suspension):
// the phase drift dominates the accelerations and the contact forces (7 % and 50 % of their
// dynamic parts at this stiffness, as the independent modal model gives too).
TEST(RailcarInteraction, RailcarWithStiffSuspensionEqualsItsAxlesAsMovingMasses) {
  constexpr double factor = 1e5, contact_damper = 1e6;
  Car stiff;
  const double S = stiff.bogie_spacing, s = stiff.axle_spacing;
  stiff.body_pitch_inertia = stiff.body_mass * S * S / 4;
  stiff.bogie_pitch_inertia = (stiff.bogie_mass + stiff.body_mass / 2) * s * s / 4;
  stiff.primary_stiffness *= factor;
  stiff.secondary_stiffness *= factor;
  stiff.primary_damping *= std::sqrt(factor);
  stiff.secondary_damping *= std::sqrt(factor);
  const double axle_load = stiff.axle_load();

  const VbiRun masses = run_case(beam_case(20) + axle_masses(stiff, axle_load / g, contact_damper));
  const VbiRun car = run_case(beam_case(20) + railcar_vehicle(stiff, contact_damper) + railcar_probes());
  const auto w = masses.history.probe("midspan"), a = masses.history.probe("midspan_acc");
  // The residual is the suspension's compliance, first order in 1/factor: the deflection's was
  // 7.5e-4 of its peak at 1e4, 6.7e-5 at 1e5; the acceleration's 8.8 % and 0.89 %.
  EXPECT_LT(relative_to_peak(car.history.probe("midspan"), w), 1e-3);
  EXPECT_LT(relative_to_peak(car.history.probe("midspan_acc"), a), 2e-2);
  for (int j = 0; j < 4; ++j) {
    const std::vector<double> N = masses.contact(j), Nc = car.contact(j);
    ASSERT_FALSE(N.empty());
    EXPECT_NEAR(Nc.front(), N.front(), 1e-9 * axle_load) << "static load, wheelset" << j + 1;
    // Measured: 2.1–2.7 % of the dynamic parts (8.3–10 kN).
    EXPECT_LT(max_difference(Nc, N), 5e-2 * dynamic_amplitude(N, axle_load)) << "wheelset" << j + 1;
  }

  // The test can fail: the same stiff car with the ICE 3's pitch inertias is no set of four
  // masses, and departs from them by more than ten times the deflection's tolerance.
  Car pitching = stiff;
  pitching.body_pitch_inertia = Car{}.body_pitch_inertia;
  pitching.bogie_pitch_inertia = Car{}.bogie_pitch_inertia;
  const VbiRun other = run_case(beam_case(20) + railcar_vehicle(pitching, contact_damper));
  EXPECT_GT(relative_to_peak(other.history.probe("midspan"), w), 1e-2);
}

// A secondary suspension of 70 N/m (1e-4 of the ICE 3's; undamped) carries the body's weight
// but none of its inertia: the body bounces at 0.009 Hz and stays where it is for the whole
// crossing, so each bogie is pressed by a constant m_c g / 2 (the spring's force changes by
// 70 N/m × 1 mm). The beam must respond as to the two bogies alone, each a half car pressed
// by that force at its centre. The nominal car (700 kN/m, 40 kN s/m) is the check that this can
// fail: its body's inertia moves the contact forces by 850–920 N and the mid-span acceleration
// by 2 % of its peak.
TEST(RailcarInteraction, RailcarWithDecoupledBodyCarriesItAsDeadLoad) {
  Car soft;
  soft.secondary_stiffness *= 1e-4;
  soft.secondary_damping = 0.0;
  const VbiRun car = run_case(beam_case(20) + railcar_vehicle(soft) + railcar_probes());
  const VbiRun bogies = run_case(beam_case(20) + bogies_as_half_cars(soft), press_half_cars);
  const VbiRun nominal = run_case(beam_case(20) + railcar_vehicle(Car{}) + railcar_probes());

  const auto w = bogies.history.probe("midspan"), a = bogies.history.probe("midspan_acc");
  // Measured: 4e-7 (deflection) and 3e-4 (acceleration) of the peaks, the nominal car 6.6e-3
  // and 2.0e-2; the tolerances sit between, well above the integration's (rtol 1e-7) noise.
  EXPECT_LT(relative_to_peak(car.history.probe("midspan"), w), 1e-4);
  EXPECT_LT(relative_to_peak(car.history.probe("midspan_acc"), a), 3e-3);
  EXPECT_GT(relative_to_peak(nominal.history.probe("midspan_acc"), a), 1e-2);
  for (int j = 0; j < 4; ++j) {
    const std::vector<double> N = bogies.contact(j), Nc = car.contact(j), Nn = nominal.contact(j);
    ASSERT_FALSE(N.empty());
    EXPECT_NEAR(N.front(), soft.axle_load(), 1e-9 * soft.axle_load()) << "static load, wheelset" << j + 1;
    EXPECT_NEAR(Nc.front(), soft.axle_load(), 1e-9 * soft.axle_load()) << "static load, wheelset" << j + 1;
    // Measured: 0.8–1.2 N of a dynamic part of 3.8–5.7 kN; the nominal car 850–920 N.
    EXPECT_LT(max_difference(Nc, N), 20.0) << "wheelset" << j + 1;
    EXPECT_GT(max_difference(Nn, N), 500.0) << "wheelset" << j + 1;
  }
}

}  // namespace
}  // namespace vbi
