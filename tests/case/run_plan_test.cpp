// The run plan's derived sizes at their edge (issue 23, class 4): moving forces crossing the
// beam's nodes are the load events (the exact method's segments, every method's event
// times), at most 5e7.
#include <gtest/gtest.h>

#include <string>

#include "vbi/case/case_error.hpp"
#include "vbi/case/load_case.hpp"
#include "vbi/case/run_plan.hpp"

namespace vbi {
namespace {

// 100 elements, 101 nodes: 495,049 forces are 49,999,949 events (accepted), one more is
// 50,000,050 (refused, naming the load and the estimate).
TEST(RunPlan, LoadEventsAreRefusedJustBeyondTheirLimit) {
  CaseSpec spec = load_case(std::string(VBI_SOURCE_DIR) + "/cases/moving_load_ss.toml", {"beam.elements_per_span=100"});
  const BeamModel beam = BeamModel::build(spec.beam);
  ASSERT_EQ(beam.node_count(), 101);
  spec.load->forces.assign(495049, MovingForce{0.0, 1000.0});
  EXPECT_NO_THROW(check_load_event_plan(spec, beam));
  spec.load->forces.push_back(MovingForce{-1.0, 1000.0});
  try {
    check_load_event_plan(spec, beam);
    ADD_FAILURE() << "50,000,050 load events were accepted";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.key_path(), "load");
    const std::string what = e.what();
    EXPECT_NE(what.find("5e+07 load events"), std::string::npos) << what;
    EXPECT_NE(what.find("beam.elements_per_span"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace vbi
