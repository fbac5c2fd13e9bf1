// A moving load built in code: the paper's Table 1 beam (simply supported, L = 0.625 m) crossed
// by 349 kgf at speed parameter α = v / (2 f₁ L) = 0.5. Runs it, keeps the history in memory,
// and compares the mid-span impact factor with the exact series (Timoshenko). Exit code 0 when
// they agree to the 8-element discretisation error.
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "vbi/analytic/moving_force_series.hpp"
#include "vbi/beam/beam_model.hpp"
#include "vbi/simulate/run.hpp"
#include "vbi/simulate/simulation_spec.hpp"

namespace {

// Receives one row per output time: t_s, position_m, then each probe (and its DAF column).
class KeepRows final : public vbi::HistorySink {
 public:
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  void begin(const std::vector<std::string>& c) override { columns = c; }
  void row(const std::vector<double>& r) override { rows.push_back(r); }
};

}  // namespace

int main() {
  const double L = 0.625, EI = 4.03e6, EA = 205.6e9 * 6.4e-3, m = 50.47, P = 349 * 9.80665;

  // 1. The beam: one span of 8 Hermite elements, pinned and roller supports.
  vbi::BeamDescription beam;
  beam.spans = {{L, {EI, EA, m}}};
  beam.elements_per_span = 8;
  beam.supports = {{vbi::SupportKind::Pinned, {}}, {vbi::SupportKind::Roller, {}}};

  // 2. The run: a constant downward force entering at x = 0, t = 0, at constant speed.
  const vbi::analytic::SimplySupportedBeam exact_beam{L, EI, m};
  const double v = exact_beam.speed_for_parameter(0.5);
  vbi::SimulationSpec spec;
  spec.beam = std::make_shared<const vbi::BeamModel>(vbi::BeamModel::build(beam));
  spec.load.kind = vbi::MovingSystemKind::Forces;
  spec.load.path = {0.0, v, 0.0};  // start, speed, acceleration
  spec.load.forces = {{0.0, P}};   // offset from the reference point, force (down +)
  spec.integrator.rtol = 1e-8;     // Adams (the paper's predictor–corrector) by default
  spec.integrator.atol = 1e-8;     // relative to the natural scales of each state
  spec.probes = {{"midspan", vbi::ProbeQuantity::Deflection, L / 2}};
  spec.t_end_s = 2 * L / v;
  spec.output_interval_s = spec.t_end_s / 200;

  // 3. Run and read the results: the summary has extremes and impact factors, the sink the rows.
  KeepRows history;
  const vbi::RunSummary result = vbi::run_simulation(spec, &history);
  if (result.status != vbi::RunStatus::Ok) {
    std::fprintf(stderr, "run failed: %s\n", result.message.c_str());
    return 1;
  }
  const vbi::ProbeSummary& mid = result.probes.front();
  const double impact = mid.impact_factor->value;

  const vbi::analytic::MovingForceSeries exact(exact_beam, P, v, 400);
  const double expected = exact.impact_factor_during_crossing(L / 2).value;
  std::printf("%zu rows of %zu columns; min %s = %.6e m at t = %.6f s\n", history.rows.size(),
              history.columns.size(), mid.probe.name.c_str(), mid.min.value, mid.min.t_s);
  std::printf("impact factor %.6f, exact %.6f (relative difference %.1e), %ld steps\n", impact, expected,
              std::abs(impact / expected - 1.0), result.stats.steps);
  // 8 elements: the FE impact factor is within 1.4e-4 of the exact one for α ≤ 1 (vbi's
  // regression suite); 3e-4 leaves a margin.
  return std::abs(impact / expected - 1.0) < 3e-4 ? 0 : 1;
}
