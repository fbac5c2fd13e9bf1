// Case files: unit strings, defaults, and errors that say where and what.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "vbi/case/load_case.hpp"

namespace vbi {
namespace {

constexpr const char* minimal = R"(
[beam]
elements_per_span = 4
supports = ["pinned", "roller"]

[beam.section]
EI = "4.03e6 N m^2"
E = "205.6 GPa"
A = "6.4e-3 m^2"
mass_per_length = "50.47 kg/m"

[[beam.spans]]
length = "0.625 m"
)";

std::string error_of(std::string_view text, const std::vector<std::string>& overrides = {}) {
  try {
    (void)load_case_from_string(text, "case.toml", overrides);
  } catch (const CaseError& e) {
    return e.what();
  }
  return "no error";
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(CaseFile, UnitStringsAreConvertedToSi) {
  const CaseSpec spec = load_case_from_string(minimal, "case.toml");
  ASSERT_EQ(spec.beam.spans.size(), 1U);
  EXPECT_DOUBLE_EQ(spec.beam.spans[0].length_m, 0.625);
  EXPECT_DOUBLE_EQ(spec.beam.spans[0].section.EI_Nm2, 4.03e6);
  EXPECT_DOUBLE_EQ(spec.beam.spans[0].section.EA_N, 205.6e9 * 6.4e-3);
  EXPECT_DOUBLE_EQ(spec.beam.spans[0].section.mass_per_length_kg_per_m, 50.47);
  EXPECT_EQ(spec.beam.supports[1].kind, SupportKind::Roller);
  EXPECT_EQ(spec.info.title, "case");
}

TEST(CaseFile, WrongUnitNamesTheKeyTheLineAndTheExpectedDimension) {
  EXPECT_EQ(error_of(replace(minimal, "length = \"0.625 m\"", "length = \"0.625 kg\"")),
            "case.toml:13:10: beam.spans[0].length = \"0.625 kg\": \"0.625 kg\" is a mass [M], expected a length "
            "[L], e.g. \"m\" or \"mm\"");
}

TEST(CaseFile, UnknownKeyIsAnErrorWithASuggestion) {
  EXPECT_EQ(error_of(replace(minimal, "EI = ", "EJ = ")),
            "case.toml:7:1: beam.section.EJ: unknown key; did you mean 'EI'?");
}

TEST(CaseFile, NegativeRigidityIsRejected) {
  EXPECT_EQ(error_of(replace(minimal, "EI = \"4.03e6 N m^2\"", "EI = \"-4.03e6 N m^2\"")),
            "case.toml:7:6: beam.section.EI = \"-4.03e6 N m^2\": must be > 0 (in N m^2)");
}

TEST(CaseFile, SpanWithZeroElementsIsRejected) {
  EXPECT_EQ(error_of(replace(minimal, "elements_per_span = 4", "elements_per_span = 0")),
            "case.toml:3:21: beam.elements_per_span = 0: must be >= 1");
}

TEST(CaseFile, MissingSectionPropertyNamesTheSpan) {
  EXPECT_EQ(error_of(replace(minimal, "mass_per_length = \"50.47 kg/m\"\n", "")),
            "case.toml:11:1: beam.spans[0]: no mass per length: mass_per_length, or density and A (give it here "
            "or in [beam.section])");
}

TEST(CaseFile, WrongSupportCountIsExplained) {
  EXPECT_EQ(error_of(replace(minimal, "[\"pinned\", \"roller\"]", "[\"pinned\"]")),
            "case.toml:4:12: beam.supports = [\"pinned\"]: 1 support given; 1 span needs 2 (one at each span end)");
}

TEST(CaseFile, TomlSyntaxErrorGivesLineAndColumn) {
  const std::string message = error_of(replace(minimal, "elements_per_span = 4", "elements_per_span = = 4"));
  EXPECT_EQ(message.rfind("case.toml:3:21: TOML syntax error: ", 0), 0U) << message;
}

TEST(CaseFile, SetOverridesAKeyWithTheSameChecks) {
  const CaseSpec spec = load_case_from_string(minimal, "case.toml", {"beam.elements_per_span=16",
                                                                      "beam.spans[0].length=1.25 m"});
  EXPECT_EQ(spec.beam.elements_per_span, 16);
  EXPECT_DOUBLE_EQ(spec.beam.spans[0].length_m, 1.25);
  EXPECT_EQ(error_of(minimal, {"beam.elements_per_span=0"}),
            "--set beam.elements_per_span=0: beam.elements_per_span = 0: must be >= 1");
  EXPECT_EQ(error_of(minimal, {"beam.elementsperspan=3"}),
            "--set beam.elementsperspan=3: beam.elementsperspan: unknown key; did you mean 'elements_per_span'?");
  EXPECT_EQ(error_of(minimal, {"beam.spans[3].length=1"}),
            "--set beam.spans[3].length=1: beam.spans: has 1 entry, index 3 is out of range");
  EXPECT_EQ(error_of(minimal, {"nonsense"}), "--set nonsense: expected KEY=VALUE (e.g. --set beam.elements_per_span=8)");
}

TEST(CaseFile, FoundationOutsideTheBeamIsRejected) {
  const std::string text = std::string(minimal) + "\n[[foundation.discrete]]\nx = \"2 m\"\nkv = \"1e6 N/m\"\n";
  EXPECT_EQ(error_of(text), "case.toml:16:5: foundation.discrete[0].x = \"2 m\": lies beyond the end of the beam "
                            "(total length 0.625 m)");
}

TEST(CaseFile, OverlappingContinuousFoundationsAreRejected) {
  const std::string text = std::string(minimal) +
                           "\n[[foundation.continuous]]\nkv = \"10 kN/m^2\"\n"
                           "[[foundation.continuous]]\nfrom = \"0.3 m\"\nkv = \"10 kN/m^2\"\n";
  EXPECT_EQ(error_of(text), "case.toml:18:8: foundation.continuous[1].from = \"0.3 m\": this range overlaps "
                            "foundation.continuous[0] ([0, 0.625] m); continuous foundations may not overlap: split "
                            "or merge them");
}

// Every shipped case and template (found on disk, so a new one is covered without a list),
// and the simulation each one describes builds (plan limits, a held beam).
TEST(CaseFile, EveryShippedCaseAndTemplateLoadsAndPlansItsRun) {
  int seen = 0;
  for (const char* folder : {"/cases", "/cases/templates", "/cases/trains"}) {
    for (const auto& entry : std::filesystem::directory_iterator(std::string(VBI_SOURCE_DIR) + folder)) {
      if (entry.path().extension() != ".toml") continue;
      ++seen;
      SCOPED_TRACE(entry.path().string());
      CaseSpec spec;
      ASSERT_NO_THROW(spec = load_case(entry.path().string()));
      if (spec.mechanism) continue;
      const auto beam = std::make_shared<const BeamModel>(BeamModel::build(spec.beam));
      if (spec.load) {
        EXPECT_NO_THROW((void)make_simulation(spec, beam));
      }
      if (spec.vehicles) {
        EXPECT_NO_THROW((void)make_vehicle_simulation(spec, beam));
      }
    }
  }
  EXPECT_GE(seen, 17);  // 11 cases, 3 templates and 3 trains are shipped: the folders were found and read
}

TEST(CaseFile, BridgeCaseHasThePapersSupports) {
  const CaseSpec spec = load_case(std::string(VBI_SOURCE_DIR) + "/cases/bridge_3span.toml");
  ASSERT_EQ(spec.beam.supports.size(), 4U);
  EXPECT_EQ(spec.beam.supports[0].kind, SupportKind::Pinned);
  EXPECT_EQ(spec.beam.supports[1].kind, SupportKind::Roller);
  EXPECT_EQ(spec.beam.supports[2].kind, SupportKind::Roller);
  EXPECT_EQ(spec.beam.supports[3].kind, SupportKind::Pinned);
  EXPECT_DOUBLE_EQ(spec.beam.spans[1].length_m, 8.0);
}

}  // namespace
}  // namespace vbi
