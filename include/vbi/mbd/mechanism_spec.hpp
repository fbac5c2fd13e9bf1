#pragma once
// A multibody system as a case file describes it: the model (bodies, joints, force elements,
// gravity), the initial state, the solver options and the probes on bodies and joints. Plain
// structs in SI, filled by the case loader from a [mechanism] table (a mechanism on rigid
// ground, run by `vbi run`); the same tables describe a vehicle's bodies, joints and forces.
// Every key, unit, default and range: docs/case-format.md, "Multibody cases".

#include <vector>

#include "vbi/enum_names.hpp"
#include "vbi/mbd/ggl_dae.hpp"
#include "vbi/mbd/mechanism_probe.hpp"
#include "vbi/mbd/model.hpp"
#include "vbi/mbd/simulate.hpp"

namespace vbi {

enum class MechanismMethod {
  Partitioned,  ///< generalized coordinate partitioning, Adams (CVODE): the paper's algorithm
  Ggl           ///< the stabilised index-2 DAE in IDA (BDF): an independent cross-check
};
/// The case-file names ([solver] method), also summary.json's.
inline constexpr EnumNames<MechanismMethod, 2> mechanism_method_names{
    {{MechanismMethod::Partitioned, "partitioned"}, {MechanismMethod::Ggl, "ggl"}}};

/// [mechanism.solver]. Only the options of the chosen method are used.
struct MechanismSolverOptions {
  MechanismMethod method = MechanismMethod::Partitioned;
  mbd::SimulationOptions partitioned;
  mbd::GglOptions ggl;
};

struct MultibodyCase {
  mbd::Model model;
  mbd::State initial;  ///< as written in the case; a run projects it onto the constraints first
  MechanismSolverOptions solver;
  std::vector<MechanismProbe> probes;
};

}  // namespace vbi
