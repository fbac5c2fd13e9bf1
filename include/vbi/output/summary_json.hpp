#pragma once
// summary.json: per-probe extremes and impact factors, contact events, integrator
// statistics and run metadata. The field names are part of vbi's command contract
// (README, docs/case-format.md); change them only with a version bump.

#include <string>
#include <vector>

#include "vbi/case_info.hpp"
#include "vbi/enum_names.hpp"
#include "vbi/simulate/run.hpp"

namespace vbi {

struct VehicleSimulationSpec;

/// How the beam was integrated: summary.json's beam.representation.
enum class BeamRepresentation { FiniteElements, Modal, Rigid };
inline constexpr EnumNames<BeamRepresentation, 3> beam_representation_names{
    {{BeamRepresentation::FiniteElements, "finite_elements"},
     {BeamRepresentation::Modal, "modal"},
     {BeamRepresentation::Rigid, "rigid"}}};
[[nodiscard]] const char* to_string(BeamRepresentation representation);
/// Modal for a reduced beam and for the exact method (modal superposition), else the FE model.
[[nodiscard]] BeamRepresentation representation_of(const SimulationSpec& spec);
/// Rigid for a rigid bridge, else as above.
[[nodiscard]] BeamRepresentation representation_of(const VehicleSimulationSpec& spec);

/// What summary.json reports about the run's set-up besides the summary.
struct SummaryContext {
  double t_end_s = 0.0;
  BeamRepresentation beam = BeamRepresentation::FiniteElements;
  IntegratorOptions integrator;
};

[[nodiscard]] std::string summary_json(const RunSummary& summary, const SummaryContext& context, const CaseInfo& info);
[[nodiscard]] std::string summary_json(const RunSummary& summary, const SimulationSpec& spec, const CaseInfo& info);

/// Every scalar of a summary as (name, value) pairs in a fixed order: the columns of sweep.csv.
struct SummaryScalar {
  std::string name;
  double value;
};
[[nodiscard]] std::vector<SummaryScalar> summary_scalars(const RunSummary& summary);

}  // namespace vbi
