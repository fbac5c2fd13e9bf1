// Bad input, table-driven: every malformed case or command line gets one exact message on
// stderr naming where and what, exit code 1, and no result directory.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;

// A valid moving-load case; each row below breaks it in one way.
constexpr const char* base_case = R"([case]
title = "bad input base"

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

[load]
kind = "force"
speed = "37 km/h"
force = "349 kgf"

[integrator]
method = "adams"

[output]
samples = 10

[[probes]]
name = "midspan"
x = "0.3125 m"
)";

const std::string kLoad = "[load]\nkind = \"force\"\nspeed = \"37 km/h\"\nforce = \"349 kgf\"\n";
const std::string kRigidWheel = "[[vehicles]]\nspeed = \"37 km/h\"\nstart = \"-0.2 m\"\n[[vehicles.bodies]]\nname = \"wheel\"\nmass = \"10 kg\"\ninertia = \"0.1 kg m^2\"\ny = \"0.1 m\"\n[[vehicles.wheels]]\nbody = \"wheel\"\nradius = \"0.1 m\"\ncontact = \"rigid\"\n";

struct BadInput {
  const char* name;
  std::vector<std::pair<std::string, std::string>> replace;  // applied in order, first match
  std::string append;
  std::vector<std::string> arguments;  // the subcommand, then extra options
  std::string message;                 // CASE stands for the case file's path
};

const std::vector<BadInput> bad_inputs = {
    {"TomlSyntaxMissingValue",
     {{"elements_per_span = 4", "elements_per_span ="}},
     "",
     {"run"},
     "error: CASE:5:20: TOML syntax error: Error while parsing key-value pair: expected value, saw '\\n'"},
    {"TomlSyntaxUnclosedString",
     {{"title = \"bad input base\"", "title = \"bad input base"}},
     "",
     {"run"},
     "error: CASE:2:24: TOML syntax error: Error while parsing string: unescaped control characters other than TAB (U+0009) are explicitly prohibited"},
    {"TomlSyntaxDuplicateKey",
     {{"elements_per_span = 4", "elements_per_span = 4\nelements_per_span = 5"}},
     "",
     {"run"},
     "error: CASE:6:21: TOML syntax error: Error while parsing key-value pair: cannot redefine existing integer 'elements_per_span'"},
    {"TomlSyntaxBadTableHeader",
     {{"[load]", "[load"}},
     "",
     {"run"},
     "error: CASE:17:6: TOML syntax error: Error while parsing table header: expected ']', saw '\\n'"},
    {"WrongTypeIntegerGivenAString",
     {{"elements_per_span = 4", "elements_per_span = \"four\""}},
     "",
     {"run"},
     "error: CASE:5:21: beam.elements_per_span = \"four\": expected an integer"},
    {"WrongTypeIntegerGivenAFloat",
     {{"elements_per_span = 4", "elements_per_span = 4.5"}},
     "",
     {"run"},
     "error: CASE:5:21: beam.elements_per_span = 4.5: expected an integer"},
    {"WrongTypeSupportsNotAnArray",
     {{"supports = [\"pinned\", \"roller\"]", "supports = \"pinned\""}},
     "",
     {"run"},
     "error: CASE:6:12: beam.supports = \"pinned\": expected an array, e.g. [\"pinned\", \"roller\"]"},
    {"WrongTypeSpansNotTables",
     {{"supports = [\"pinned\", \"roller\"]", "supports = [\"pinned\", \"roller\"]\nspans = 3"}, {"[[beam.spans]]\nlength = \"0.625 m\"\n", ""}},
     "",
     {"run"},
     "error: CASE:7:9: beam.spans = 3: expected an array of tables ([[...]])"},
    {"WrongTypeTitleNotAString",
     {{"title = \"bad input base\"", "title = 3"}},
     "",
     {"run"},
     "error: CASE:2:9: case.title = 3: expected a string"},
    {"WrongTypeSpeedIsABoolean",
     {{"speed = \"37 km/h\"", "speed = true"}},
     "",
     {"run"},
     "error: CASE:19:9: load.speed = true: expected a speed [L T^-1] as a number in m/s or a string with a unit"},
    {"UnknownTopLevelTable",
     {},
     "\n[integrater]\nmethod = \"bdf\"\n",
     {"run"},
     "error: CASE:32:2: integrater: unknown key; did you mean 'integrator'?"},
    {"UnknownBeamKey",
     {{"elements_per_span = 4", "elements_per_spam = 4"}},
     "",
     {"run"},
     "error: CASE:5:1: beam.elements_per_spam: unknown key; did you mean 'elements_per_span'?"},
    {"UnknownSectionKey",
     {{"EI = \"4.03e6 N m^2\"", "EJ = \"4.03e6 N m^2\""}},
     "",
     {"run"},
     "error: CASE:9:1: beam.section.EJ: unknown key; did you mean 'EI'?"},
    {"UnknownLoadKey",
     {{"speed = \"37 km/h\"", "speed = \"37 km/h\"\nsped = 3"}},
     "",
     {"run"},
     "error: CASE:20:1: load.sped: unknown key; did you mean 'speed'?"},
    {"UnknownProbeKey",
     {{"x = \"0.3125 m\"", "x = \"0.3125 m\"\nquantiy = \"velocity\""}},
     "",
     {"run"},
     "error: CASE:31:1: probes[0].quantiy: unknown key; did you mean 'quantity'?"},
    {"MissingBeamTable",
     {{"[beam]\nelements_per_span = 4\nsupports = [\"pinned\", \"roller\"]\n\n[beam.section]\nEI = \"4.03e6 N m^2\"\nE = \"205.6 GPa\"\nA = \"6.4e-3 m^2\"\nmass_per_length = \"50.47 kg/m\"\n\n[[beam.spans]]\nlength = \"0.625 m\"\n\n", ""}},
     "",
     {"run"},
     "error: CASE: missing required table [beam] (or [mechanism] for a multibody system on rigid ground)"},
    {"MissingSupports",
     {{"supports = [\"pinned\", \"roller\"]\n", ""}},
     "",
     {"run"},
     "error: CASE:4:1: beam: missing required key 'supports' (one per span end, e.g. [\"pinned\", \"roller\"])"},
    {"MissingSpanLength",
     {{"length = \"0.625 m\"", "EA = 1e9"}},
     "",
     {"run"},
     "error: CASE:14:1: beam.spans[0]: missing required key 'length' (a length [L] in m)"},
    {"MissingSpeed",
     {{"speed = \"37 km/h\"\n", ""}},
     "",
     {"run"},
     "error: CASE:17:1: load: missing required key 'speed' (a speed [L T^-1] in m/s)"},
    {"MissingForce",
     {{"force = \"349 kgf\"\n", ""}},
     "",
     {"run"},
     "error: CASE:17:1: load: a moving load needs 'force' or [[load.forces]]"},
    {"MissingProbePosition",
     {{"x = \"0.3125 m\"\n", ""}},
     "",
     {"run"},
     "error: CASE:28:1: probes[0]: missing required key 'x' (a length [L] in m)"},
    {"MissingMassOfAMovingMass",
     {{"kind = \"force\"", "kind = \"mass\""}, {"force = \"349 kgf\"\n", ""}},
     "",
     {"run"},
     "error: CASE:17:1: load: missing required key 'mass' (a mass [M] in kg)"},
    {"NegativeFlexuralRigidity",
     {{"EI = \"4.03e6 N m^2\"", "EI = \"-4.03e6 N m^2\""}},
     "",
     {"run"},
     "error: CASE:9:6: beam.section.EI = \"-4.03e6 N m^2\": must be > 0 (in N m^2)"},
    {"ZeroSpanLength",
     {{"length = \"0.625 m\"", "length = 0"}},
     "",
     {"run"},
     "error: CASE:15:10: beam.spans[0].length = 0: must be > 0 (in m)"},
    {"NegativeMassPerLength",
     {{"mass_per_length = \"50.47 kg/m\"", "mass_per_length = -50.47"}},
     "",
     {"run"},
     "error: CASE:12:19: beam.section.mass_per_length = -50.47: must be > 0 (in kg/m)"},
    {"NanModulus",
     {{"E = \"205.6 GPa\"", "E = nan"}},
     "",
     {"run"},
     "error: CASE:10:5: beam.section.E = nan: must be a finite number"},
    {"InfiniteArea",
     {{"A = \"6.4e-3 m^2\"", "A = inf"}},
     "",
     {"run"},
     "error: CASE:11:5: beam.section.A = inf: must be a finite number"},
    {"ZeroSpeed",
     {{"speed = \"37 km/h\"", "speed = 0"}},
     "",
     {"run"},
     "error: CASE:19:9: load.speed = 0: must be > 0 (in m/s)"},
    {"NegativeSpeed",
     {{"speed = \"37 km/h\"", "speed = \"-37 km/h\""}},
     "",
     {"run"},
     "error: CASE:19:9: load.speed = \"-37 km/h\": must be > 0 (in m/s)"},
    {"NanSpeedInAUnitString",
     {{"speed = \"37 km/h\"", "speed = \"nan m/s\""}},
     "",
     {"run"},
     "error: CASE:19:9: load.speed = \"nan m/s\": \"nan m/s\" is not a finite number"},
    {"ZeroElementsPerSpan",
     {{"elements_per_span = 4", "elements_per_span = 0"}},
     "",
     {"run"},
     "error: CASE:5:21: beam.elements_per_span = 0: must be >= 1"},
    {"SpeedInKilograms",
     {{"speed = \"37 km/h\"", "speed = \"37 kg\""}},
     "",
     {"run"},
     "error: CASE:19:9: load.speed = \"37 kg\": \"37 kg\" is a mass [M], expected a speed [L T^-1], e.g. \"m/s\" or \"km/h\""},
    {"ForceInMetres",
     {{"force = \"349 kgf\"", "force = \"349 m\""}},
     "",
     {"run"},
     "error: CASE:20:9: load.force = \"349 m\": \"349 m\" is a length [L], expected a force [M L T^-2], e.g. \"N\", \"kN\" or \"kgf\""},
    {"FlexuralRigidityInPascals",
     {{"EI = \"4.03e6 N m^2\"", "EI = \"4.03e6 Pa\""}},
     "",
     {"run"},
     "error: CASE:9:6: beam.section.EI = \"4.03e6 Pa\": \"4.03e6 Pa\" is a modulus (or stiffness per unit length) [M L^-1 T^-2], expected a flexural rigidity [M L^3 T^-2], e.g. \"N m^2\""},
    {"UnknownUnit",
     {{"length = \"0.625 m\"", "length = \"0.625 furlong\""}},
     "",
     {"run"},
     "error: CASE:15:10: beam.spans[0].length = \"0.625 furlong\": in \"0.625 furlong\": unknown unit 'furlong' (see docs/units.md for the known units)"},
    {"UnitWithTwoSlashes",
     {{"speed = \"37 km/h\"", "speed = \"37 km/h/s\""}},
     "",
     {"run"},
     "error: CASE:19:9: load.speed = \"37 km/h/s\": in \"37 km/h/s\": only one '/' is allowed"},
    {"UnknownSupportKind",
     {{"supports = [\"pinned\", \"roller\"]", "supports = [\"pinned\", \"hinge\"]"}},
     "",
     {"run"},
     "error: CASE:6:23: beam.supports[1] = \"hinge\": expected one of \"free\", \"pinned\", \"roller\", \"clamped\", \"elastic\""},
    {"TooFewSupports",
     {{"supports = [\"pinned\", \"roller\"]", "supports = [\"pinned\"]"}},
     "",
     {"run"},
     "error: CASE:6:12: beam.supports = [\"pinned\"]: 1 support given; 1 span needs 2 (one at each span end)"},
    {"ElasticSupportWithoutSprings",
     {{"supports = [\"pinned\", \"roller\"]", "supports = [\"pinned\", \"elastic\"]"}},
     "",
     {"run"},
     "error: CASE:6:23: beam.supports[1] = \"elastic\": an elastic support needs springs: {type = \"elastic\", kv = ...}"},
    {"DiscreteFoundationOutsideTheBeam",
     {},
     "\n[[foundation.discrete]]\nx = \"1 m\"\nkv = \"1e6 N/m\"\n",
     {"run"},
     "error: CASE:33:5: foundation.discrete[0].x = \"1 m\": lies beyond the end of the beam (total length 0.625 m)"},
    {"ContinuousFoundationReversedRange",
     {},
     "\n[[foundation.continuous]]\nfrom = \"0.5 m\"\nto = \"0.2 m\"\nkv = \"10 kN/m^2\"\n",
     {"run"},
     "error: CASE:34:6: foundation.continuous[0].to = \"0.2 m\": must be greater than 'from'"},
    {"OverlappingContinuousFoundations",
     {},
     "\n[[foundation.continuous]]\nto = \"0.4 m\"\nkv = \"10 kN/m^2\"\n[[foundation.continuous]]\nfrom = \"0.3 m\"\nkv = \"10 kN/m^2\"\n",
     {"run"},
     "error: CASE:36:8: foundation.continuous[1].from = \"0.3 m\": this range overlaps foundation.continuous[0] ([0, 0.4] m); continuous foundations may not overlap: split or merge them"},
    {"NegativeFoundationStiffness",
     {},
     "\n[[foundation.continuous]]\nkv = \"-10 kN/m^2\"\n",
     {"run"},
     "error: CASE:33:6: foundation.continuous[0].kv = \"-10 kN/m^2\": must be >= 0 (in N/m^2)"},
    {"ZeroWheelRadius",
     {{"kind = \"force\"", "kind = \"mass\"\nmass = \"349 kg\"\ncontact = \"hertz\""}, {"force = \"349 kgf\"\n", ""}},
     "\n[load.hertz]\nwheel_radius = 0\n",
     {"run"},
     "error: CASE:34:16: load.hertz.wheel_radius = 0: must be > 0 (in m)"},
    {"PoissonRatioAboveOneHalf",
     {{"kind = \"force\"", "kind = \"mass\"\nmass = \"349 kg\"\ncontact = \"hertz\""}, {"force = \"349 kgf\"\n", ""}},
     "\n[load.hertz]\npoisson_wheel = 0.7\n",
     {"run"},
     "error: CASE:34:17: load.hertz.poisson_wheel = 0.7: must lie in (-1, 0.5)"},
    {"NegativeEndTime",
     {{"samples = 10", "t_end = \"-1 s\""}},
     "",
     {"run"},
     "error: CASE:26:9: output.t_end = \"-1 s\": must be > 0 (in s)"},
    {"ZeroEndTime",
     {{"samples = 10", "t_end = 0"}},
     "",
     {"run"},
     "error: CASE:26:9: output.t_end = 0: must be > 0 (in s)"},
    {"UnknownIntegrator",
     {{"method = \"adams\"", "method = \"rk4\""}},
     "",
     {"run"},
     "error: CASE:23:10: integrator.method = \"rk4\": expected one of \"adams\", \"bdf\", \"exact\", \"alpha\""},
    {"ExactMethodWithMovingMass",
     {{"kind = \"force\"", "kind = \"mass\"\nmass = \"349 kg\""}, {"force = \"349 kgf\"\n", ""},
      {"method = \"adams\"", "method = \"exact\""}},
     "",
     {"run"},
     "error: CASE:23:10: integrator.method = \"exact\": \"exact\" is for moving forces ([load] kind = \"force\"); a moving mass couples to the beam: use \"adams\""},
    {"ExactMethodWithNewtonIteration",
     {{"method = \"adams\"", "method = \"exact\"\nnonlinear = \"newton\""}},
     "",
     {"run"},
     "error: CASE:24:13: integrator.nonlinear = \"newton\": not used by method = \"exact\" (it does not step in time)"},
    {"CutoffOnDeflectionProbe",
     {{"method = \"adams\"", "method = \"exact\""}},
     "[[probes]]\nname = \"w2\"\nx = \"0.3 m\"\ncutoff = \"30 Hz\"\n",
     {"run"},
     "error: CASE:34:10: probes[1].cutoff = \"30 Hz\": only for quantity = \"acceleration\""},
    {"BdfWithFixedPointIteration",
     {{"method = \"adams\"", "method = \"bdf\"\nnonlinear = \"fixed_point\""}},
     "",
     {"run"},
     "error: CASE:24:13: integrator.nonlinear = \"fixed_point\": BDF is for stiff problems and needs \"newton\""},
    {"RelativeToleranceAboveOne",
     {{"method = \"adams\"", "method = \"adams\"\nrtol = 2"}},
     "",
     {"run"},
     "error: CASE:24:8: integrator.rtol = 2: must lie in (0, 1)"},
    {"AdamsOrderAboveTwelve",
     {{"method = \"adams\"", "method = \"adams\"\nmax_order = 13"}},
     "",
     {"run"},
     "error: CASE:24:13: integrator.max_order = 13: must lie in [1, 12]"},
    {"ProbeBeyondTheBeam",
     {{"x = \"0.3125 m\"", "x = \"0.7 m\""}},
     "",
     {"run"},
     "error: CASE:30:5: probes[0].x = \"0.7 m\": lies beyond the end of the beam (total length 0.625 m)"},
    {"ProbeAtNegativeX",
     {{"x = \"0.3125 m\"", "x = \"-0.1 m\""}},
     "",
     {"run"},
     "error: CASE:30:5: probes[0].x = \"-0.1 m\": must be >= 0 (in m)"},
    {"ProbeOfUnknownQuantity",
     {{"x = \"0.3125 m\"", "x = \"0.3125 m\"\nquantity = \"stress\""}},
     "",
     {"run"},
     "error: CASE:31:12: probes[0].quantity = \"stress\": expected one of \"deflection\", \"velocity\", \"acceleration\", \"longitudinal\", \"rotation\", \"moment\", \"contact_force\", \"mass_displacement\""},
    {"TwoProbesWithOneName",
     {},
     "\n[[probes]]\nname = \"midspan\"\nx = \"0.2 m\"\n",
     {"run"},
     "error: CASE:33:8: probes[1].name = \"midspan\": another probe already has this name"},
    {"ProbeNameWithASpace",
     {{"name = \"midspan\"", "name = \"mid span\""}},
     "",
     {"run"},
     "error: CASE:29:8: probes[0].name = \"mid span\": use letters, digits and '_' only (it becomes a CSV column name)"},
    {"ContactForceProbeWithoutAMass",
     {},
     "\n[[probes]]\nname = \"contact\"\nquantity = \"contact_force\"\n",
     {"run"},
     "error: CASE:34:12: probes[1].quantity = \"contact_force\": needs a moving mass ([load] kind = \"mass\")"},
    {"ReductionWithoutModesOrCutoff",
     {{"[beam.section]", "[beam.reduction]\nstatic_correction = true\n\n[beam.section]"}},
     "",
     {"run"},
     "error: CASE:8:1: beam.reduction: give 'modes' (a count) or 'cutoff' (a frequency)"},
    {"BothIntervalAndSamples",
     {{"samples = 10", "samples = 10\ninterval = \"1 ms\""}},
     "",
     {"run"},
     "error: CASE:26:11: output.samples = 10: give either 'interval' or 'samples', not both"},
    {"DampingRatioAboveOne",
     {{"[beam.section]", "[beam.damping]\nratios = [1.5]\n\n[beam.section]"}},
     "",
     {"run"},
     "error: CASE:9:11: beam.damping.ratios[0] = 1.5: must lie in [0, 1)"},
    {"SetOfAnUnknownKey",
     {},
     "",
     {"run", "--set", "load.sped=3"},
     "error: --set load.sped=3: load.sped: unknown key; did you mean 'speed'?"},
    {"SetOfAValueThatIsNotAQuantity",
     {},
     "",
     {"run", "--set", "load.speed=fast"},
     "error: --set load.speed=fast: load.speed = \"fast\": \"fast\" does not start with a number (expected e.g. \"37 km/h\")"},
    {"SetWithoutEquals",
     {},
     "",
     {"run", "--set", "load.speed"},
     "error: --set load.speed: expected KEY=VALUE (e.g. --set beam.elements_per_span=8)"},
    {"SetIndexOutOfRange",
     {},
     "",
     {"run", "--set", "beam.spans[2].length=1"},
     "error: --set beam.spans[2].length=1: beam.spans: has 1 entry, index 2 is out of range"},
    {"SweepWithAnEmptyRange",
     {},
     "",
     {"sweep", "--vary", "load.speed="},
     "error: --vary load.speed=: expected KEY=START:STOP:COUNT or KEY=v1,v2,..."},
    {"SweepWithZeroValues",
     {},
     "",
     {"sweep", "--vary", "load.speed=1:10:0"},
     "error: --vary load.speed=1:10:0: COUNT must be an integer >= 1 (got \"0\")"},
    {"SweepRangeOfMixedDimensions",
     {},
     "",
     {"sweep", "--vary", "load.speed=1 m/s:10 kg:3"},
     "error: --vary load.speed=1 m/s:10 kg:3: START and STOP differ in dimension"},
    {"SweepOfAnUnknownKey",
     {},
     "",
     {"sweep", "--vary", "load.sped=1,2"},
     "error: --vary load.sped=1,2: load.sped: unknown key; did you mean 'speed'?"},
    // Found by the fuzzer: a carriage return in a --set value (a CRLF line pasted in).
    {"SetValueWithAControlCharacter",
     {},
     "",
     {"run", "--set", "load.speed=50 km/h\r"},
     "error: --set load.speed=50 km/h\\x0d: load.speed: the value cannot be read (Error while parsing string: unescaped control characters other than TAB (U+0009) are explicitly prohibited)"},
    // A one-wheel vehicle instead of the load (kRigidWheel), broken in one way each.
    {"RigidWheelWithAStiffness",
     {{kLoad, kRigidWheel + "stiffness = \"1e9 N/m\"\n"}},
     "",
     {"run"},
     "error: CASE:29:13: vehicles[0].wheels[0].stiffness = \"1e9 N/m\": not for contact = \"rigid\" (the wheel stays on the surface)"},
    {"RigidWheelThatBrakes",
     {{kLoad, kRigidWheel + "braking = \"locked\"\nfriction = 0.5\n"}},
     "",
     {"run"},
     "error: CASE:29:11: vehicles[0].wheels[0].braking = \"locked\": rigid contact is for free-rolling wheels (braking and drive torques need \"hertz\" or \"linear\" contact)"},
    // Asked for by name: without `linear`, BDF and alpha take "dense" on a rigid wheel.
    {"RigidWheelWithTheStructuredNewtonSolve",
     {{kLoad, kRigidWheel}, {"method = \"adams\"", "method = \"bdf\"\nlinear = \"structured\""}},
     "",
     {"run"},
     "error: CASE: integrator.linear: rigid wheel contact couples the wheel forces algebraically, which vbi's structured Newton solve does not model: use integrator.linear = \"dense\" with BDF, or the Adams method"},
    // Hostile input (issue 13): overflow named, plans refused before any work.
    {"IndexBeyondAnyArray",
     {},
     "",
     {"run", "--set", "beam.spans[99999999999999999999].length=1"},
     "error: --set beam.spans[99999999999999999999].length=1: beam.spans[99999999999999999999].length: index "
     "[99999999999999999999] is out of range (a case's arrays are far shorter)"},
    {"NumberBeyondDoubleRange",
     {{"speed = \"37 km/h\"", "speed = \"1e400 m/s\""}},
     "",
     {"run"},
     "error: CASE:19:9: load.speed = \"1e400 m/s\": \"1e400 m/s\": the number is out of range (beyond about 1.8e308 "
     "or below 2.2e-308)"},
    // 0.625 m at 37 km/h and as long again: t_end = 0.1216 s, so 1.2e11 rows of 3 columns.
    {"OutputIntervalWouldWriteTerabytes",
     {{"samples = 10", "interval = \"1e-12 s\""}},
     "",
     {"run"},
     "error: CASE: output.interval: the history would have 1.22e+11 rows (~6.2e+03 GB); raise output.interval or "
     "lower output.samples (or raise output.max_rows, now 10000000)"},
    {"SpeedSoLowTheRunLastsForever",
     {{"speed = \"37 km/h\"", "speed = \"1e-12 m/s\""}},
     "",
     {"run"},
     "error: CASE: load.speed: the run would last 1.25e+12 s of simulated time (more than 30 days); the speed is too "
     "low to cross the beam; raise it or give output.t_end"},
    // 0.625 m at 1e300 m/s: the crossing takes 6e-301 s, an underflow once blamed on stiffness.
    {"SpeedSoHighTheRunLastsNoTime",
     {{"speed = \"37 km/h\"", "speed = \"1e300 m/s\""}},
     "",
     {"run"},
     "error: CASE: load.speed: the run would last 1.25e-300 s of simulated time (less than 1 ns); the speed is beyond "
     "any vehicle; lower it or give output.t_end"},
    {"MoreElementsThanAnyStudy",
     {{"elements_per_span = 4", "elements_per_span = 1000000"}},
     "",
     {"run"},
     "error: CASE:5:21: beam.elements_per_span = 1000000: 1000000 elements a span: at most 100000"},
    {"FreeFreeBeamInARun",
     {{"supports = [\"pinned\", \"roller\"]", "supports = [\"free\", \"free\"]"}},
     "",
     {"run"},
     "error: CASE: beam.supports: the beam translates vertically and rotates about x = 0 m with nothing to resist it "
     "(no support, spring or foundation); the static reference of the impact factor needs a beam that is held (e.g. "
     "supports = [\"pinned\", \"roller\"])"},
    {"StaticOfABeamFreeToSlide",
     {{"supports = [\"pinned\", \"roller\"]", "supports = [\"roller\", \"roller\"]"}},
     "[static]\nself_weight = true\n",
     {"static"},
     "error: CASE: static: the beam is a mechanism: it slides along x with no support, spring or foundation to "
     "resist it, so the static response is not unique (add a support that holds it, e.g. supports = [\"pinned\", "
     "\"roller\"])"},
    {"SweepCountBeyondAMillion",
     {},
     "",
     {"sweep", "--vary", "load.speed=1:2:100000000000"},
     "error: --vary load.speed=1:2:100000000000: COUNT 100000000000 is more than a sweep runs (at most 1000000)"},
    {"SweepGridBeyondAMillion",
     {},
     "",
     {"sweep", "--vary", "load.speed=1:2:1000", "--vary", "output.samples=1:2000:2000"},
     "error: the --vary grid has more than 1000000 points; split the sweep"},
};

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

class BadInputIsRejected : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputIsRejected, WithTheExactMessageAnExitCodeAndNothingWritten) {
  const BadInput& bad = GetParam();
  const fs::path dir = fs::temp_directory_path() / ("vbi_bad_input_" + std::string(bad.name));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string text = base_case;
  for (const auto& [from, to] : bad.replace) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }
  text += bad.append;
  const fs::path case_file = dir / "case.toml";
  std::ofstream(case_file) << text;
  const fs::path out = dir / "results";
  std::string command = std::string(VBI_CLI) + " " + bad.arguments.front() + " " + shell_quote(case_file.string()) +
                        " -o " + shell_quote(out.string());
  for (std::size_t i = 1; i < bad.arguments.size(); ++i) command += " " + shell_quote(bad.arguments[i]);
  command += " 2>&1";
  std::string output;
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe) != nullptr) output += buffer.data();
  const int status = pclose(pipe);
  std::string expected = bad.message;
  const auto placeholder = expected.find("CASE");
  if (placeholder != std::string::npos) expected.replace(placeholder, 4, case_file.string());
  EXPECT_EQ(output, expected + "\n");
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 1);
  EXPECT_FALSE(fs::exists(out)) << "a result directory was created";
  fs::remove_all(dir);
}

std::string bad_input_name(const ::testing::TestParamInfo<BadInput>& param) { return param.param.name; }

INSTANTIATE_TEST_SUITE_P(CaseFilesAndOptions, BadInputIsRejected, ::testing::ValuesIn(bad_inputs), bad_input_name);

}  // namespace
