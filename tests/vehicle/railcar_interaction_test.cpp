// A railway car ([[vehicles]] type = "railcar") crossing a simply supported beam, against
// references that use none of vbi's beam or vehicle code:
//
//   1. an independent modal solution written here: the beam by its sine modes (closed-form ωₙ,
//      mass-normalised shapes), the car as the textbook 10-DOF linear model (body and bogies
//      bounce and pitch, wheelsets bounce), wheels on linear contact springs, integrated by the
//      average-acceleration Newmark rule with a fixed small step;
//   2. the limit of a very stiff suspension: the car's four axles as independent moving masses
//      (one-wheel vbi vehicles) when its inertias are those of point masses at the axles;
//   3. the limit of a very soft secondary suspension: the body's weight as dead load on the
//      bogies (two vbi half cars, the bogies, each pressed by a constant force).
//
// The car is an ICE 3 intermediate car (cases/trains/ice3.toml: Goicolea 2014 via TTB-2D) on
// the 20 m deck of cases/rail_ss_20m.toml (EI = 8.0e10 N m², 25 t/m, f₁ = 7.02 Hz) at 300 km/h.
// The wheels roll on a linear contact spring of 1e9 N/m (the tangent stiffness of a Hertz
// wheel of that load is 1.4e9 N/m; a rail pad is softer). The car starts at rest in static
// equilibrium on the rigid approach, its leading axle 0.5 m before the bridge: vbi's static
// start then leaves the beam undeformed and every spring at its static load, and so starts the
// reference (its coordinates are deviations from that state, zero at t = 0).

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <fmt/ranges.h>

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
constexpr double lead_start = -0.5;    // m, the leading axle at t = 0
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
  [[nodiscard]] std::vector<double> times() const {
    std::vector<double> out;
    for (const auto& r : rows) out.push_back(r[0]);
    return out;
  }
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

double contact_damping = 0.0;
std::string wheel_keys() {
  return fmt::format("radius = \"0.46 m\"\ncontact = \"linear\"\nstiffness = \"{:.17g} N/m\"\ndamping = \"{:.17g} N s/m\"\n", contact_stiffness, contact_damping);
}

std::string railcar_vehicle(const Car& c, const std::string& name = "coach") {
  return fmt::format(R"(
[[vehicles]]
name = "{}"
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
                     name, lead_start, speed, wheel_keys(), c.body_mass, c.body_pitch_inertia, c.bogie_mass,
                     c.bogie_pitch_inertia, c.wheelset_mass, c.bogie_spacing, c.axle_spacing, c.primary_stiffness,
                     c.primary_damping, c.secondary_stiffness, c.secondary_damping);
}

std::string railcar_probes(const std::string& name = "coach") {
  std::string text = fmt::format("[[probes]]\nname = \"body_acc\"\nquantity = \"ay\"\nvehicle = \"{}\"\nbody = \"body\"\n", name);
  for (int j = 1; j <= 4; ++j) {
    text += fmt::format("[[probes]]\nname = \"N{}\"\nquantity = \"contact_force\"\nvehicle = \"{}\"\nwheel = \"wheelset{}\"\n",
                        j, name, j);
  }
  return text;
}

struct VbiRun {
  Table history;
  RunSummary summary;
  double seconds = 0.0;
};

VbiRun run_case(const std::string& text, void (*edit)(CaseSpec&) = nullptr) {
  const auto start = std::chrono::steady_clock::now();
  CaseSpec spec = load_case_from_string(text, "railcar.toml");
  if (edit) edit(spec);
  const BeamModel beam = BeamModel::build(spec.beam);
  VbiRun r;
  Collect sink(r.history);
  r.summary = run_vehicle_simulation(make_vehicle_simulation(spec, beam), &sink);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.summary.status, RunStatus::Ok) << r.summary.message;
  return r;
}

double peak(const std::vector<double>& x) {
  double p = 0.0;
  for (double v : x) p = std::max(p, std::abs(v));
  return p;
}

// max_k |a_k − b_k| over the common samples, and the index where it is largest.
double max_difference(const std::vector<double>& a, const std::vector<double>& b, std::size_t* where = nullptr) {
  double d = 0.0;
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t k = 0; k < n; ++k) {
    if (std::abs(a[k] - b[k]) > d) {
      d = std::abs(a[k] - b[k]);
      if (where) *where = k;
    }
  }
  return d;
}

std::vector<double> minus(const std::vector<double>& a, double c) {
  std::vector<double> out(a);
  for (double& v : out) v -= c;
  return out;
}

// Four one-body vehicles, each a wheel of mass `mass` on the contact spring, at the car's axles.
std::string axle_masses(const Car& c, double mass) {
  const double offsets[4] = {0.0, -c.axle_spacing, -c.bogie_spacing, -c.bogie_spacing - c.axle_spacing};
  std::string text;
  for (int j = 0; j < 4; ++j) {
    text += fmt::format(R"(
[[vehicles]]
name = "axle{}"
start = "{:.17g} m"
speed = "{:.17g} m/s"
[[vehicles.bodies]]
name = "mass"
mass = "{:.17g} kg"
inertia = "1 kg m^2"
x = "0 m"
y = "0.46 m"
[[vehicles.wheels]]
body = "mass"
{})",
                        j + 1, lead_start + offsets[j], speed, mass, wheel_keys());
  }
  return text;
}

// The car's two bogies as half cars (the bogie frame the body, the wheelsets its unsprung
// masses on the primary suspension), named front and rear.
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
                        names[k], lead_start - k * c.bogie_spacing, speed, wheel_keys(), c.bogie_mass,
                        c.bogie_pitch_inertia, c.axle_spacing, c.axle_spacing / 2, c.wheelset_mass,
                        c.primary_stiffness, c.primary_damping);
  }
  for (int j = 0; j < 4; ++j) {
    text += fmt::format("[[probes]]\nname = \"N{}\"\nquantity = \"contact_force\"\nvehicle = \"{}\"\nwheel = \"{}\"\n",
                        j + 1, names[j / 2], j % 2 == 0 ? "front_axle" : "rear_axle");
  }
  return text;
}

// ---- the probe ---------------------------------------------------------------------------------

[[maybe_unused]] std::string with_rtol(std::string text, const char* rtol) {
  const auto a = text.find("rtol = 1e-7");
  text.replace(a, 11, std::string("rtol = ") + rtol);
  const auto b = text.find("atol = 1e-7");
  text.replace(b, 11, std::string("atol = ") + rtol);
  return text;
}

// Each half car of bogies_as_half_cars() carries half the body's weight as a constant force at
// its centre, with its primary springs' free lengths and its heights those of a builder that
// knew the load (the railcar's geometry).
void press_half_cars(CaseSpec& spec) {
  const Car c;
  const double W = c.body_mass * g / 2;  // per bogie
  for (auto& v : spec.vehicles->vehicles) {
    v.model.forces.applied_forces.push_back({"body_weight", 0, mbd::Vec2::Zero(), mbd::Vec2(0.0, -W)});
    const double per_axle = W / 2;
    for (auto& sp : v.model.forces.springs) {
      const double extra = per_axle / (2 * sp.stiffness_N_per_m);  // each half spring k/2 carries half
      if (sp.name.ends_with("_top")) sp.free_length_m += extra;
      if (sp.name.ends_with("_bottom")) sp.free_length_m -= extra;
    }
    for (std::size_t b = 0; b < v.model.bodies.size(); ++b) {
      v.initial.q[mbd::coordinate_index(static_cast<mbd::BodyIndex>(b), mbd::Coordinate::Y)] -= per_axle / contact_stiffness;
    }
  }
}

TEST(RailcarInteraction, ExploreModal) {
  const History h = modal_crossing(railcar_model(Car{}), Beam{}, 10, 1e-4);
  EXPECT_GT(peak(h.w_mid), 0.0);
}

TEST(RailcarInteraction, ExploreStiff) {
  Car stiff;
  const double S = stiff.bogie_spacing, s = stiff.axle_spacing;
  stiff.body_pitch_inertia = stiff.body_mass * S * S / 4;
  stiff.bogie_pitch_inertia = (stiff.bogie_mass + stiff.body_mass / 2) * s * s / 4;
  const double mass = stiff.axle_load() / g;
  std::string probes;
  for (int j = 1; j <= 4; ++j) probes += fmt::format("[[probes]]\nname = \"N{}\"\nquantity = \"contact_force\"\nvehicle = \"axle{}\"\nwheel = \"mass\"\n", j, j);
  for (double cd : {0.0, 3e5, 1e6}) {
  contact_damping = cd;
  const VbiRun m = run_case(beam_case(20) + axle_masses(stiff, mass) + probes);
  const auto wm = m.history.probe("midspan"), am = m.history.probe("midspan_acc");
  fmt::print("contact damping {}\n", cd);
  for (double factor : {1e4, 1e5}) {
    for (bool damp : {true}) {
      Car c = stiff;
      c.primary_stiffness *= factor;
      c.secondary_stiffness *= factor;
      if (damp) {
        c.primary_damping *= std::sqrt(factor);
        c.secondary_damping *= std::sqrt(factor);
      }
      const VbiRun r = run_case(beam_case(20) + railcar_vehicle(c) + railcar_probes());
      const auto w = r.history.probe("midspan");
      std::size_t k = 0;
      const double d = max_difference(w, wm, &k);
      double dn = 0.0;
      for (int j = 1; j <= 4; ++j) dn = std::max(dn, max_difference(r.history.probe(fmt::format("N{}", j)), m.history.probe(fmt::format("N{}", j))));
      fmt::print("factor {} damping scaled {}: {:.2f} s steps {}, dw/peak {:.3e} at t {:.3f}; da/peak {:.3e}; dN {:.3e} of dyn {:.3e}\n", factor, damp, r.seconds, r.summary.stats.steps,
                 d / peak(wm), r.history.times()[k], max_difference(r.history.probe("midspan_acc"), am) / peak(am), dn, peak(minus(m.history.probe("N1"), stiff.axle_load())));
    }
  }
  }
  contact_damping = 0.0;
}

TEST(RailcarInteraction, ExploreStiffModal) {
  Car stiff;
  const double S = stiff.bogie_spacing, s = stiff.axle_spacing;
  stiff.body_pitch_inertia = stiff.body_mass * S * S / 4;
  stiff.bogie_pitch_inertia = (stiff.bogie_mass + stiff.body_mass / 2) * s * s / 4;
  LinearVehicle masses;
  masses.M = Eigen::MatrixXd::Identity(4, 4) * (stiff.axle_load() / g);
  masses.C = Eigen::MatrixXd::Zero(4, 4);
  masses.K = Eigen::MatrixXd::Zero(4, 4);
  masses.wheel_dof = {0, 1, 2, 3};
  masses.wheel_offset = {0.0, -s, -S, -S - s};
  masses.static_load.assign(4, stiff.axle_load());
  const History hm = modal_crossing(masses, Beam{}, 50, 1e-5);
  const VbiRun m = run_case(beam_case(20) + axle_masses(stiff, stiff.axle_load() / g) + "[[probes]]\nname = \"N1\"\nquantity = \"contact_force\"\nvehicle = \"axle1\"\nwheel = \"mass\"\n");
  fmt::print("masses vbi vs modal: dw {:.3e} dN1 {:.3e}\n", max_difference(m.history.probe("midspan"), hm.w_mid) / peak(hm.w_mid),
             max_difference(m.history.probe("N1"), hm.contact[0]));
  for (double factor : {1e3, 1e4, 1e5, 1e6}) {
    Car c = stiff;
    c.primary_stiffness *= factor;
    c.secondary_stiffness *= factor;
    const History h = modal_crossing(railcar_model(c), Beam{}, 50, 1e-5);
    double dn = 0.0;
    std::size_t k = 0;
    for (int j = 0; j < 4; ++j) dn = std::max(dn, max_difference(h.contact[j], hm.contact[j], j == 0 ? &k : nullptr));
    fmt::print("modal factor {}: dw {:.3e} da {:.3e} dN {:.3e} (N1 at t {:.3f}: {:.6e} vs {:.6e})\n", factor, max_difference(h.w_mid, hm.w_mid) / peak(hm.w_mid),
               max_difference(h.a_mid, hm.a_mid) / peak(hm.a_mid), dn, h.t[k], h.contact[0][k], hm.contact[0][k]);
  }
}

TEST(RailcarInteraction, ExploreSensitivity) {
  const History ref = modal_crossing(railcar_model(Car{}), Beam{}, 100, 1e-5);
  auto show = [&](const char* what, const Car& c) {
    const History h = modal_crossing(railcar_model(c), Beam{}, 100, 1e-5);
    fmt::print("{}: dw {:.3e} da {:.3e} dab {:.3e}\n", what, max_difference(h.w_mid, ref.w_mid) / peak(ref.w_mid),
               max_difference(h.a_mid, ref.a_mid) / peak(ref.a_mid), max_difference(h.a_body, ref.a_body) / peak(ref.a_body));
  };
  Car c;
  c.bogie_pitch_inertia *= 1.19;
  show("bogie pitch +19%", c);
  c = Car{};
  c.body_pitch_inertia *= 1.1;
  show("body pitch +10%", c);
  c = Car{};
  c.primary_stiffness *= 1.1;
  show("primary k +10%", c);
  c = Car{};
  c.secondary_stiffness *= 1.1;
  show("secondary k +10%", c);
  c = Car{};
  c.secondary_damping *= 1.1;
  show("secondary c +10%", c);
  c = Car{};
  c.wheelset_mass *= 1.1;
  show("wheelset m +10%", c);
  fmt::print("min contact force {:.4e}\n", *std::min_element(ref.contact[0].begin(), ref.contact[0].end()));
}

TEST(RailcarInteraction, ExploreSoft) {
  for (double factor : {1e-4, 1e-6}) {
  Car soft;
  soft.secondary_stiffness *= factor;
  soft.secondary_damping = 0.0;
  const VbiRun r = run_case(beam_case(20) + railcar_vehicle(soft) + railcar_probes());
  const VbiRun h = run_case(beam_case(20) + bogies_as_half_cars(soft), press_half_cars);
  const VbiRun n = run_case(beam_case(20) + railcar_vehicle(Car{}) + railcar_probes());
  Car stiff_secondary;
  stiff_secondary.secondary_stiffness *= 10;
  const VbiRun n10 = run_case(beam_case(20) + railcar_vehicle(stiff_secondary) + railcar_probes());
  fmt::print("factor {}: soft {:.2f} s, half cars {:.2f} s\n", factor, r.seconds, h.seconds);
  const auto w = r.history.probe("midspan"), wh = h.history.probe("midspan"), wn = n.history.probe("midspan");
  std::size_t k = 0;
  const double d = max_difference(w, wh, &k);
  fmt::print("dw/peak soft {:.3e} (t {:.3f}) nominal {:.3e} 10x secondary {:.3e}\n", d / peak(wh), r.history.times()[k], max_difference(wn, wh) / peak(wh),
             max_difference(n10.history.probe("midspan"), wh) / peak(wh));
  const auto a = r.history.probe("midspan_acc"), ah = h.history.probe("midspan_acc"), an = n.history.probe("midspan_acc");
  fmt::print("da/peak soft {:.3e} nominal {:.3e}\n", max_difference(a, ah) / peak(ah), max_difference(an, ah) / peak(ah));
  for (int j = 1; j <= 4; ++j) {
    const auto N = r.history.probe(fmt::format("N{}", j)), Nh = h.history.probe(fmt::format("N{}", j)),
               Nn = n.history.probe(fmt::format("N{}", j));
    fmt::print("N{}: N0 {:.6e} {:.6e}, dyn peak {:.4e}, soft {:.3e} N, nominal {:.3e} N\n", j, N[0], Nh[0], peak(minus(Nh, Car{}.axle_load())),
               max_difference(N, Nh), max_difference(Nn, Nh));
  }
  }
}

}  // namespace
}  // namespace vbi
