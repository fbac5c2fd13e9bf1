#pragma once
// Shared set-up for transient tests: the paper's Table 1 beam and a history collector.

#include <memory>
#include <vector>

#include "vbi/analytic/moving_force_series.hpp"
#include "vbi/simulate/run.hpp"

namespace vbi::testing {

// Table 1: L = 0.625 m, EI = 4.03e6 N m², m = 50.47 kg/m; EA = E A with Table 2's E.
inline constexpr double L = 0.625, EI = 4.03e6, m_beam = 50.47, EA = 205.6e9 * 6.4e-3;
inline constexpr double P = 349 * 9.80665;  // 349 kgf

inline analytic::SimplySupportedBeam table1() { return {L, EI, m_beam}; }

inline BeamModel ss_beam(int elements) {
  BeamDescription d;
  d.spans = {{L, {EI, EA, m_beam}}};
  d.elements_per_span = elements;
  d.supports = {{SupportKind::Pinned, {}}, {SupportKind::Roller, {}}};
  return BeamModel::build(d);
}

/// A constant force P crossing at speed parameter α; runs to 2τ (τ = L/v).
inline SimulationSpec moving_force(int elements, double alpha, double force = P) {
  SimulationSpec s;
  s.beam = std::make_shared<const BeamModel>(ss_beam(elements));
  const double v = table1().speed_for_parameter(alpha);
  s.load.kind = MovingSystemKind::Forces;
  s.load.path = {0.0, v, 0.0};
  s.load.forces = {{0.0, force}};
  s.integrator.rtol = 1e-8;
  s.integrator.atol = 1e-8;
  s.probes = {{"midspan", ProbeQuantity::Deflection, L / 2}};
  s.t_end_s = 2 * L / v;
  s.output_interval_s = s.t_end_s / 400;
  return s;
}

class Collect final : public HistorySink {
 public:
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  void begin(const std::vector<std::string>& c) override { columns = c; }
  void row(const std::vector<double>& r) override { rows.push_back(r); }
  [[nodiscard]] std::size_t column(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (columns[i] == name) return i;
    }
    return columns.size();
  }
};

}  // namespace vbi::testing
