// Case file → CaseSpec: the only code that knows the TOML layout of a case.

#include "vbi/case/load_case.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "axle_file.hpp"
#include "multibody_reader.hpp"
#include "profile_reader.hpp"
#include "vbi/case/run_plan.hpp"
#include "vbi/rail/hslm.hpp"
#include "toml_reader.hpp"
#include "vehicle_reader.hpp"

namespace vbi {
namespace {

using detail::Range;
using detail::TableReader;
namespace dim = units::dim;

std::string fnv1a_hex(std::string_view text, const std::vector<std::string>& overrides) {
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&h](std::string_view s) {
    for (const char c : s) {
      h ^= static_cast<unsigned char>(c);
      h *= 1099511628211ULL;
    }
  };
  mix(text);
  for (const auto& o : overrides) {
    mix("\n--set ");
    mix(o);
  }
  return fmt::format("{:016x}", h);
}

// FNV-1a 64 of a file's bytes ("unreadable" when it cannot be read: the hash then changes
// when it can again).
std::string file_content_hash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "unreadable";
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return fnv1a_hex(bytes.str(), {});
}

// ---- --set overrides ---------------------------------------------------------------

struct PathSegment {
  std::string key;
  int index = -1;  // beam.spans[1] → {"spans", 1}
};

std::vector<PathSegment> split_key_path(const std::string& key, const SourceLocation& where) {
  std::vector<PathSegment> out;
  std::size_t start = 0;
  while (start <= key.size()) {
    const std::size_t dot = key.find('.', start);
    std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    PathSegment seg;
    if (const auto bracket = part.find('['); bracket != std::string::npos) {
      if (part.back() != ']') throw CaseError(where, key, ": malformed index (expected e.g. beam.spans[1].EI)");
      const std::string digits = part.substr(bracket + 1, part.size() - bracket - 2);
      if (digits.empty() || !std::all_of(digits.begin(), digits.end(), ::isdigit)) {
        throw CaseError(where, key, ": malformed index (expected e.g. beam.spans[1].EI)");
      }
      // Any index past a few million is past every array a case can hold: say so, don't throw.
      if (digits.size() > 7) {
        throw CaseError(where, key, fmt::format(": index [{}] is out of range (a case's arrays are far shorter)", digits));
      }
      seg.index = std::stoi(digits);
      part.resize(bracket);
    }
    if (part.empty()) throw CaseError(where, key, ": empty key segment");
    seg.key = part;
    out.push_back(seg);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return out;
}

void apply_override(toml::table& root, const std::string& text) {
  // Messages name the override as given, control characters escaped (\r would overwrite the line).
  std::string shown;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    shown += u < 0x20 || u == 0x7f ? fmt::format("\\x{:02x}", u) : std::string(1, c);
  }
  const SourceLocation where{"--set " + shown, 0, 0};
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw CaseError(where, "", "expected KEY=VALUE (e.g. --set beam.elements_per_span=8)");
  }
  const std::string key = text.substr(0, eq);
  const std::string value = text.substr(eq + 1);
  if (value.empty()) throw CaseError(where, key, ": the value is empty");
  const auto segments = split_key_path(key, where);

  toml::table* table = &root;
  std::string walked;
  for (std::size_t i = 0; i + 1 < segments.size(); ++i) {
    const auto& seg = segments[i];
    walked += (walked.empty() ? "" : ".") + seg.key;
    toml::node* child = table->get(seg.key);
    if (seg.index >= 0) {
      toml::array* array = child ? child->as_array() : nullptr;
      if (array == nullptr) throw CaseError(where, walked, ": is not an array of tables in the case file");
      if (static_cast<std::size_t>(seg.index) >= array->size()) {
        throw CaseError(where, walked, fmt::format(": has {} entr{}, index {} is out of range", array->size(),
                                                   array->size() == 1 ? "y" : "ies", seg.index));
      }
      child = array->get(static_cast<std::size_t>(seg.index));
      walked += fmt::format("[{}]", seg.index);
    } else if (child == nullptr) {
      child = &table->insert_or_assign(seg.key, toml::table{}).first->second;
    }
    table = child->as_table();
    if (table == nullptr) throw CaseError(where, walked, ": is not a table");
  }
  const auto& last = segments.back();
  if (last.index >= 0) throw CaseError(where, key, ": cannot override one element of a list; give the whole list");
  // VALUE is TOML if it parses as such, else a bare string (so 37 km/h needs no quotes).
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value, where.file);
  } catch (const toml::parse_error&) {
    std::string quoted = "\"";
    for (const char c : value) {
      if (c == '"' || c == '\\') quoted += '\\';
      quoted += c;
    }
    try {
      parsed = toml::parse("v = " + quoted + "\"", where.file);  // keeps the --set source
    } catch (const toml::parse_error& e) {
      // Not TOML and not a string either: control characters, invalid UTF-8.
      throw CaseError(where, key, fmt::format(": the value cannot be read ({})", e.description()));
    }
  }
  toml::node* node = parsed.get("v");
  // Moved, not copied: toml++ keeps a node's source region only on move, and that is how
  // errors in the value name "--set KEY=VALUE". `parsed` is discarded right after.
  node->visit([&](auto&& v) { table->insert_or_assign(last.key, std::move(v)); });  // NOLINT(bugprone-move-forwarding-reference)
}

// ---- sections ----------------------------------------------------------------------

struct PartialSection {
  std::optional<double> EI, EA, E, I, A, mass_per_length, density;
};

PartialSection read_partial_section(TableReader& t) {
  PartialSection s;
  s.EI = t.optional_quantity("EI", dim::flexural_rigidity, Range::positive());
  s.EA = t.optional_quantity("EA", dim::force, Range::positive());
  s.E = t.optional_quantity("E", dim::pressure, Range::positive());
  s.I = t.optional_quantity("I", dim::second_moment_of_area, Range::positive());
  s.A = t.optional_quantity("A", dim::area, Range::positive());
  s.mass_per_length = t.optional_quantity("mass_per_length", dim::mass_per_length, Range::positive());
  s.density = t.optional_quantity("density", dim::density, Range::positive());
  return s;
}

PartialSection merged(const PartialSection& base, const PartialSection& over) {
  PartialSection s = base;
  auto take = [](std::optional<double>& a, const std::optional<double>& b) {
    if (b) a = b;
  };
  take(s.EI, over.EI);
  take(s.EA, over.EA);
  take(s.E, over.E);
  take(s.I, over.I);
  take(s.A, over.A);
  take(s.mass_per_length, over.mass_per_length);
  take(s.density, over.density);
  return s;
}

SectionProperties resolve_section(const PartialSection& s, const TableReader& where) {
  SectionProperties out;
  auto missing = [&](const char* what) {
    where.fail_here(fmt::format(": no {} (give it here or in [beam.section])", what));
  };
  if (s.EI) {
    out.EI_Nm2 = *s.EI;
  } else if (s.E && s.I) {
    out.EI_Nm2 = *s.E * *s.I;
  } else {
    missing("flexural rigidity: EI, or E and I");
  }
  if (s.EA) {
    out.EA_N = *s.EA;
  } else if (s.E && s.A) {
    out.EA_N = *s.E * *s.A;
  } else {
    missing("axial rigidity: EA, or E and A");
  }
  if (s.mass_per_length) {
    out.mass_per_length_kg_per_m = *s.mass_per_length;
  } else if (s.density && s.A) {
    out.mass_per_length_kg_per_m = *s.density * *s.A;
  } else {
    missing("mass per length: mass_per_length, or density and A");
  }
  return out;
}

PointSprings read_springs(TableReader& t) {
  PointSprings p;
  p.vertical_N_per_m = t.quantity_or("kv", dim::stiffness, 0.0, Range::non_negative());
  p.longitudinal_N_per_m = t.quantity_or("kl", dim::stiffness, 0.0, Range::non_negative());
  p.rotational_Nm_per_rad = t.quantity_or("kr", dim::moment, 0.0, Range::non_negative());
  p.vertical_damping_Ns_per_m = t.quantity_or("cv", dim::damping, 0.0, Range::non_negative());
  p.longitudinal_damping_Ns_per_m = t.quantity_or("cl", dim::damping, 0.0, Range::non_negative());
  p.rotational_damping_Nms_per_rad = t.quantity_or("cr", dim::rotational_damping, 0.0, Range::non_negative());
  return p;
}

void read_supports(TableReader& beam, BeamDescription& d) {
  const toml::node* n = beam.node("supports");
  if (n == nullptr) beam.fail_here(": missing required key 'supports' (one per span end, e.g. [\"pinned\", \"roller\"])");
  const auto* array = n->as_array();
  if (array == nullptr) beam.fail_node(*n, beam.key_path("supports"), "expected an array, e.g. [\"pinned\", \"roller\"]");
  if (array->size() != d.spans.size() + 1) {
    beam.fail_node(*n, beam.key_path("supports"),
                   fmt::format("{} support{} given; {} span{} need{} {} (one at each span end)", array->size(),
                               array->size() == 1 ? "" : "s", d.spans.size(), d.spans.size() == 1 ? "" : "s",
                               d.spans.size() == 1 ? "s" : "", d.spans.size() + 1));
  }
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::node& item = *array->get(i);
    const std::string path = fmt::format("{}[{}]", beam.key_path("supports"), i);
    Support s;
    if (const auto* name = item.as_string()) {
      const std::optional<SupportKind> kind = value_of(support_kind_names, name->get());
      if (!kind) beam.fail_node(item, path, "expected one of \"free\", \"pinned\", \"roller\", \"clamped\", \"elastic\"");
      s.kind = *kind;
      if (s.kind == SupportKind::Elastic) beam.fail_node(item, path, "an elastic support needs springs: {type = \"elastic\", kv = ...}");
    } else if (const auto* table = item.as_table()) {
      TableReader t(*table, path, SourceLocation{});
      s.kind = t.enum_or("type", support_kind_names, SupportKind::Pinned);
      s.springs = read_springs(t);
      t.finish();
    } else {
      beam.fail_node(item, path, "expected a support name or a table {type = ..., kv = ...}");
    }
    d.supports.push_back(s);
  }
}

void check_inside(TableReader& t, std::string_view key, double x, double length) {
  if (x > length * (1 + 1e-12)) {
    t.fail(key, fmt::format("lies beyond the end of the beam (total length {} m)", length));
  }
}

void read_reduction(TableReader& r, BeamReduction& out);

void read_beam(TableReader& beam, BeamDescription& d, BeamReduction& reduction) {
  // 100,000 elements a span is far past any convergence study and the edge of a quick factorisation.
  const long long elements = beam.integer_or("elements_per_span", 4, 1, std::numeric_limits<long long>::max());
  if (elements > 100000) beam.fail("elements_per_span", fmt::format("{} elements a span: at most 100000", elements));
  d.elements_per_span = static_cast<int>(elements);
  d.mass_matrix = beam.enum_or("mass_matrix", mass_matrix_kind_names, MassMatrixKind::Consistent);
  PartialSection defaults;
  if (auto section = beam.table("section")) {
    defaults = read_partial_section(*section);
    section->finish();
  }
  auto spans = beam.tables("spans");
  if (spans.empty()) beam.fail_here(": missing required key 'spans' (add [[beam.spans]] with a length)");
  for (auto& span : spans) {
    Span s;
    s.length_m = span.quantity("length", dim::length, Range::positive());
    s.section = resolve_section(merged(defaults, read_partial_section(span)), span);
    span.finish();
    d.spans.push_back(s);
  }
  double total = 0.0;
  for (const auto& s : d.spans) total += s.length_m;
  read_supports(beam, d);
  for (auto& seg : beam.tables("segments")) {
    Segment s;
    s.from_m = seg.quantity("from", dim::length, Range::non_negative());
    s.to_m = seg.quantity("to", dim::length, Range::positive());
    check_inside(seg, "to", s.to_m, total);
    if (s.to_m <= s.from_m) seg.fail("to", "must be greater than 'from'");
    s.section = resolve_section(merged(defaults, read_partial_section(seg)), seg);
    seg.finish();
    d.segments.push_back(s);
  }
  if (auto damping = beam.table("damping")) {
    const auto alpha = damping->optional_quantity("alpha", dim::frequency, Range::non_negative());
    const auto beta = damping->optional_quantity("beta", dim::time, Range::non_negative());
    const auto ratios = damping->quantity_list("ratios", dim::dimensionless, Range{0.0, 1.0, true, false});
    const toml::node* modes = damping->node("modes");
    if ((alpha || beta) && !ratios.empty()) damping->fail("ratios", "give either alpha/beta or ratios, not both");
    if (alpha || beta) d.rayleigh = RayleighDamping{alpha.value_or(0.0), beta.value_or(0.0)};
    if (!ratios.empty()) {
      ModalDampingRatios m;
      m.ratio_a = ratios[0];
      m.ratio_b = ratios.size() > 1 ? ratios[1] : ratios[0];
      if (ratios.size() > 2) damping->fail("ratios", "expected one or two damping ratios");
      if (modes != nullptr) {
        const auto* a = modes->as_array();
        if (a == nullptr || a->size() != 2 || !a->get(0)->is_integer() || !a->get(1)->is_integer()) {
          damping->fail("modes", "expected two mode numbers, e.g. [1, 2]");
        }
        m.mode_a = static_cast<int>(a->get(0)->as_integer()->get());
        m.mode_b = static_cast<int>(a->get(1)->as_integer()->get());
        if (m.mode_a < 1 || m.mode_b <= m.mode_a) damping->fail("modes", "expected 1 <= first < second");
      }
      d.modal_damping = m;
    } else if (modes != nullptr) {
      damping->fail("modes", "only meaningful with 'ratios'");
    }
    damping->finish();
  }
  if (auto r = beam.table("reduction")) read_reduction(*r, reduction);
  beam.finish();
}

void read_foundations(TableReader& f, BeamDescription& d, double total) {
  for (auto& c : f.tables("continuous")) {
    ContinuousFoundation cf;
    cf.from_m = c.quantity_or("from", dim::length, 0.0, Range::non_negative());
    cf.to_m = c.quantity_or("to", dim::length, total, Range::positive());
    check_inside(c, "to", cf.to_m, total);
    if (cf.to_m <= cf.from_m) c.fail("to", "must be greater than 'from'");
    cf.vertical_N_per_m2 = c.quantity_or("kv", dim::pressure, 0.0, Range::non_negative());
    cf.vertical_damping_Ns_per_m2 = c.quantity_or("cv", dim::damping_per_length, 0.0, Range::non_negative());
    cf.longitudinal_N_per_m2 = c.quantity_or("kl", dim::pressure, 0.0, Range::non_negative());
    cf.longitudinal_damping_Ns_per_m2 = c.quantity_or("cl", dim::damping_per_length, 0.0, Range::non_negative());
    for (std::size_t j = 0; j < d.continuous_foundations.size(); ++j) {
      const auto& o = d.continuous_foundations[j];
      if (cf.from_m < o.to_m && o.from_m < cf.to_m) {
        c.fail("from", fmt::format("this range overlaps foundation.continuous[{}] ([{}, {}] m); "
                                   "continuous foundations may not overlap: split or merge them",
                                   j, o.from_m, o.to_m));
      }
    }
    c.finish();
    d.continuous_foundations.push_back(cf);
  }
  for (auto& p : f.tables("discrete")) {
    DiscreteFoundation df;
    df.x_m = p.quantity("x", dim::length, Range::non_negative());
    check_inside(p, "x", df.x_m, total);
    df.springs = read_springs(p);
    for (std::size_t j = 0; j < d.discrete_foundations.size(); ++j) {
      if (std::abs(d.discrete_foundations[j].x_m - df.x_m) <= 1e-9 * total) {
        p.fail("x", fmt::format("foundation.discrete[{}] is already at this x; combine them into one entry", j));
      }
    }
    p.finish();
    d.discrete_foundations.push_back(df);
  }
  f.finish();
}

StaticLoadCase read_static(TableReader& s, double total) {
  StaticLoadCase loads;
  if (s.boolean_or("self_weight", false)) {
    loads.gravity_m_per_s2 = s.quantity_or("gravity", dim::acceleration, 9.80665, Range::positive());
  } else if (s.has("gravity")) {
    s.fail("gravity", "only used with self_weight = true");
  }
  for (auto& l : s.tables("loads")) {
    PointLoad p;
    p.x_m = l.quantity("x", dim::length, Range::non_negative());
    check_inside(l, "x", p.x_m, total);
    p.fy_N = -l.quantity_or("force", dim::force, 0.0, Range::any());  // downward +
    p.fx_N = l.quantity_or("horizontal", dim::force, 0.0, Range::any());
    p.moment_Nm = l.quantity_or("moment", dim::moment, 0.0, Range::any());
    l.finish();
    loads.point_loads.push_back(p);
  }
  s.finish();
  return loads;
}

void read_reduction(TableReader& r, BeamReduction& out) {
  out.enabled = r.boolean_or("enabled", true);
  out.mode_count = static_cast<int>(r.integer_or("modes", 0, 1, std::numeric_limits<long long>::max()));
  out.cutoff_Hz = r.quantity_or("cutoff", dim::frequency, 0.0, Range::positive());
  if (out.enabled && out.mode_count == 0 && out.cutoff_Hz == 0.0) {
    r.fail_here(": give 'modes' (a count) or 'cutoff' (a frequency)");
  }
  if (out.mode_count > 0 && r.has("cutoff")) r.fail("cutoff", "give either 'modes' or 'cutoff', not both");
  out.static_correction = r.boolean_or("static_correction", true);
  out.include_longitudinal = r.boolean_or("longitudinal", false);
  r.finish();
}

// Table 2 of the paper: steel wheel on a steel beam.
constexpr double table2_E_wheel = 206.0e9, table2_nu_wheel = 0.29, table2_E_beam = 205.6e9, table2_nu_beam = 0.30;
constexpr double default_wheel_radius = 0.1;  // not in the paper; see docs/case-format.md

// HSLM-B (EN 1991-2 Figure 6.13): N forces of 170 kN at spacing d, both read from the
// figure for the span by the user; vbi does not hold the figure's values.
const char* const hslm_b_needs =
    "HSLM-B needs hslm_b = { N = ..., d = \"... m\" }: N point forces of 170 kN at a uniform spacing d, "
    "read for the span from EN 1991-2 Figure 6.13 (N from 10 to 20, d from 2.5 m to 3.5 m); "
    "vbi does not hold that figure's values";

Train read_hslm_b(TableReader& parent) {
  auto h = parent.table("hslm_b");
  if (!h) parent.fail_here(fmt::format(": {}", hslm_b_needs));
  if (!h->has("N")) h->fail_here(fmt::format(": missing N. {}", hslm_b_needs));
  const auto N = static_cast<int>(h->integer_or("N", 0, hslm_b_min_forces, hslm_b_max_forces));
  const double d = h->quantity("d", dim::length, Range::closed(hslm_b_min_spacing_m, hslm_b_max_spacing_m));
  h->finish();
  return hslm_b_train(N, d);
}

std::string unknown_train_message(const std::string& name) {
  std::vector<std::string> names = builtin_train_names();
  names.emplace_back("HSLM-B");
  const std::string hint = detail::closest_match(name, names);
  return fmt::format("unknown train \"{}\"{}; the built-in trains are HSLM-A1 ... HSLM-A10 and HSLM-B (vbi trains)", name,
                     hint.empty() ? "" : fmt::format(" (did you mean \"{}\"?)", hint));
}

MovingLoadSpec read_load(TableReader& l, std::vector<CaseInput>& inputs) {
  MovingLoadSpec load;
  const std::string kind = l.choice_or("kind", {"force", "mass", "train"}, "force");
  load.path.speed_m_per_s = l.quantity("speed", dim::speed, Range::positive());
  load.path.acceleration_m_per_s2 = l.quantity_or("acceleration", dim::acceleration, 0.0, Range::any());
  load.path.start_m = l.quantity_or("start", dim::length, 0.0, Range::any());
  load.gravity_m_per_s2 = l.quantity_or("gravity", dim::acceleration, 9.80665, Range::positive());
  if (kind == "force") {
    load.kind = MovingSystemKind::Forces;
    if (l.has("mass")) l.fail("mass", "only for kind = \"mass\"");
    if (l.has("contact")) l.fail("contact", "only for kind = \"mass\"");
    if (auto f = l.optional_quantity("force", dim::force, Range::any())) load.forces.push_back({0.0, *f});
    for (auto& t : l.tables("forces")) {
      MovingForce f;
      f.offset_m = t.quantity_or("offset", dim::length, 0.0, Range::any());
      f.downward_N = t.quantity("force", dim::force, Range::any());
      t.finish();
      load.forces.push_back(f);
    }
    if (load.forces.empty()) l.fail_here(": a moving load needs 'force' or [[load.forces]]");
  } else if (kind == "train") {
    // A train's axles as moving forces: built in (EN 1991-2 HSLM-A) or from a CSV file.
    load.kind = MovingSystemKind::Forces;
    for (const char* key : {"force", "forces", "mass", "contact"}) {
      if (l.has(key)) l.fail(key, "not for kind = \"train\": the train gives the axles and their forces");
    }
    if (l.has("train") == l.has("axles")) {
      l.fail_here(": a train needs either 'train' (a built-in name, see vbi trains) or 'axles' (a CSV file x_m,force_N)");
    }
    Train train;
    if (l.has("train")) {
      const std::string name = l.string_or("train", "");
      if (is_hslm_b(name)) {
        train = read_hslm_b(l);
      } else {
        auto found = builtin_train(name);
        if (!found) l.fail("train", unknown_train_message(name));
        train = std::move(*found);
      }
    } else {
      train = detail::read_axle_file(l.string_or("axles", ""), l.file().file);
      inputs.push_back({l.key_path("axles"), train.source_file, {}});
    }
    if (l.has("hslm_b") && !is_hslm_b(train.name)) l.fail("hslm_b", "only for train = \"HSLM-B\"");
    load.forces = train.moving_forces();
  } else {
    load.mass_kg = l.quantity("mass", dim::mass, Range::positive());
    const std::string contact = l.choice_or("contact", {"continuous", "hertz"}, "continuous");
    load.kind = contact == "hertz" ? MovingSystemKind::MassHertz : MovingSystemKind::MassContinuous;
    if (l.has("force")) l.fail("force", "a moving mass carries its weight m g; 'force' is for kind = \"force\"");
  }
  if (auto h = l.table("hertz")) {
    // Read and checked whatever the contact model, so that a case can switch models with
    // --set load.contact=...; used only when contact = "hertz".
    if (kind != "mass") h->fail_here(": only used with kind = \"mass\"");
    if (auto k = h->optional_quantity("stiffness", dim::hertz_stiffness, Range::positive())) {
      load.hertz_N_per_m1_5 = *k;
      for (const char* key : {"wheel_radius", "E_wheel", "E_beam", "poisson_wheel", "poisson_beam"}) {
        if (h->has(key)) h->fail(key, "give either 'stiffness' or the materials and radius, not both");
      }
    } else {
      const double radius = h->quantity_or("wheel_radius", dim::length, default_wheel_radius, Range::positive());
      const double E1 = h->quantity_or("E_wheel", dim::pressure, table2_E_wheel, Range::positive());
      const double n1 = h->quantity_or("poisson_wheel", dim::dimensionless, table2_nu_wheel, Range{-1.0, 0.5, false, false});
      const double E2 = h->quantity_or("E_beam", dim::pressure, table2_E_beam, Range::positive());
      const double n2 = h->quantity_or("poisson_beam", dim::dimensionless, table2_nu_beam, Range{-1.0, 0.5, false, false});
      load.hertz_N_per_m1_5 = hertz_constant(E1, n1, E2, n2, radius);
    }
    h->finish();
  } else if (load.kind == MovingSystemKind::MassHertz) {
    load.hertz_N_per_m1_5 = hertz_constant(table2_E_wheel, table2_nu_wheel, table2_E_beam, table2_nu_beam,
                                           default_wheel_radius);
  }
  l.finish();
  return load;
}

RailCheckSpec read_rail(TableReader& r, const CaseSpec& spec, double total_length_m) {
  RailCheckSpec rail;
  bool wants_hslm_b = false;
  if (const toml::node* trains = r.node("trains")) {
    const auto* list = trains->as_array();
    if (!list || list->empty()) r.fail("trains", "expected a list of train names, e.g. [\"HSLM-A1\", \"HSLM-A2\"]");
    for (const auto& item : *list) {
      const auto* name = item.as_string();
      if (!name) r.fail_node(item, r.key_path("trains"), "expected a train name (a string)");
      if (is_hslm_b(name->get())) {
        if (wants_hslm_b) r.fail_node(item, r.key_path("trains"), "HSLM-B is listed twice");
        wants_hslm_b = true;
        rail.trains.push_back(read_hslm_b(r));
        continue;
      }
      auto train = builtin_train(name->get());
      if (!train) r.fail_node(item, r.key_path("trains"), unknown_train_message(name->get()));
      rail.trains.push_back(std::move(*train));
    }
    if (r.has("hslm_b") && !wants_hslm_b) r.fail("hslm_b", "trains does not list \"HSLM-B\"");
  } else if (spec.beam.spans.size() == 1 && spec.beam.spans.front().length_m < 7.0 * (1.0 - 1e-9)) {
    // Table 6.4: a simple span under 7 m is checked with HSLM-B. 7 m itself is HSLM-A's, and so
    // is a span within 1e-9 of it (a unit's rounding: "700 cm" reads as 7.000000000000001 m).
    if (!r.has("hslm_b")) {
      r.fail_here(fmt::format(": a single span of {} m (under 7 m) is checked with HSLM-B (EN 1991-2 Table 6.4). {}; "
                              "or list the trains to run in trains = [...]",
                              spec.beam.spans.front().length_m, hslm_b_needs));
    }
    rail.trains.push_back(read_hslm_b(r));
  } else {
    for (const auto& name : builtin_train_names()) rail.trains.push_back(*builtin_train(name));
    // HSLM-B beside HSLM-A: Table 6.4 asks for both where the deck's local modes matter.
    if (r.has("hslm_b")) rail.trains.push_back(read_hslm_b(r));
  }
  rail.max_line_speed_m_per_s = r.quantity("max_line_speed", dim::speed, Range::positive());
  if (!r.has("speeds")) {
    // The default grid's size follows from max_line_speed (40 m/s to 1.2 × it, steps of at most
    // 2.5 km/h): estimated in floating point (1e300 m/s must not wrap an integer) and held to
    // what `speeds` accepts, before anything is built.
    const double to = std::max(40.0, 1.2 * rail.max_line_speed_m_per_s);
    const double estimate = std::ceil((to - 40.0) / (2.5 / 3.6) - 1e-9) + 1;
    if (!(estimate <= rail_max_speeds)) {
      r.fail("max_line_speed", fmt::format("{:.6g} m/s makes a default grid of {:.3g} speeds (40 m/s to 1.2 x it in steps "
                                           "of 2.5 km/h), more than {}: check the unit, or give speeds = "
                                           "\"FROM:TO:COUNT\"",
                                           rail.max_line_speed_m_per_s, estimate, rail_max_speeds));
    }
  }
  if (r.has("speeds")) {
    const std::string text = r.string_or("speeds", "");
    const auto a = text.find(':');
    const auto b = a == std::string::npos ? a : text.find(':', a + 1);
    if (b == std::string::npos || text.find(':', b + 1) != std::string::npos) {
      r.fail("speeds", fmt::format("\"{}\": expected FROM:TO:COUNT, e.g. \"40 m/s:116 m/s:77\"", text));
    }
    try {
      rail.speed_from_m_per_s = units::parse_as(text.substr(0, a), dim::speed);
      rail.speed_to_m_per_s = units::parse_as(text.substr(a + 1, b - a - 1), dim::speed);
    } catch (const std::exception& e) {
      r.fail("speeds", fmt::format("\"{}\": {}", text, e.what()));
    }
    int count = 0;
    const std::string c = text.substr(b + 1);
    const auto [ptr, ec] = std::from_chars(c.data(), c.data() + c.size(), count);
    if (ec != std::errc() || ptr != c.data() + c.size() || count < 1 || count > rail_max_speeds) {
      r.fail("speeds", fmt::format("\"{}\": COUNT must be a whole number from 1 to {}", text, rail_max_speeds));
    }
    if (!(*rail.speed_from_m_per_s > 0.0) || *rail.speed_to_m_per_s < *rail.speed_from_m_per_s ||
        (count == 1 && *rail.speed_to_m_per_s != *rail.speed_from_m_per_s)) {
      r.fail("speeds", fmt::format("\"{}\": expected 0 < FROM <= TO (FROM = TO for one speed)", text));
    }
    rail.speed_count = count;
  }
  rail.ballasted = r.choice_or("track", {"ballasted", "direct"}, "ballasted") == "ballasted";
  if (r.has("bridge_type")) {
    const std::string type = r.choice_or("bridge_type", {"steel", "composite", "prestressed", "reinforced", "filler_beam"}, "");
    rail.bridge_type = rail_bridge_type_from(type);
  }
  if (!rail.bridge_type && !spec.beam.rayleigh && !spec.beam.modal_damping) {
    r.fail_here(": give bridge_type (\"steel\", \"prestressed\" or \"reinforced\": EN 1991-2 Table 6.6 damping) "
                "or the damping in [beam.damping]");
  }
  if (rail.bridge_type && (spec.beam.rayleigh || spec.beam.modal_damping)) {
    r.fail("bridge_type", "give either bridge_type (Table 6.6 damping) or [beam.damping], not both");
  }
  rail.interaction_damping = r.boolean_or("interaction_damping", false);
  if (rail.interaction_damping && !rail.bridge_type) {
    r.fail("interaction_damping", "adds to the Table 6.6 damping: needs bridge_type");
  }
  rail.deck_x_m = r.quantity_list("deck", dim::length, Range::closed(0.0, total_length_m));
  if (rail.deck_x_m.empty()) {
    double x = 0.0;
    for (const auto& s : spec.beam.spans) {
      rail.deck_x_m.push_back(x + s.length_m / 2);
      x += s.length_m;
    }
  }
  // A deck point on a support that holds the deck (pinned, roller, clamped) never moves: its
  // acceleration is 0 and its φ'dyn undefined, a "pass" that checks nothing. "On" is within
  // 1e-9 of the beam's length, the tolerance with which the beam locates any point.
  {
    double at = 0.0;
    for (std::size_t i = 0; i < spec.beam.supports.size(); ++i) {
      const SupportKind kind = spec.beam.supports[i].kind;
      const bool holds = kind == SupportKind::Pinned || kind == SupportKind::Roller || kind == SupportKind::Clamped;
      for (double x : rail.deck_x_m) {
        if (holds && std::abs(x - at) <= 1e-9 * total_length_m) {
          r.fail("deck", fmt::format("{} m is on support {} ({}), where the deck does not move; put the deck points "
                                     "inside the spans (default: every mid-span)",
                                     x, i, name_of(support_kind_names, kind)));
        }
      }
      if (i < spec.beam.spans.size()) at += spec.beam.spans[i].length_m;
    }
  }
  rail.determinant_length_m = r.optional_quantity("determinant_length", dim::length, Range::positive());
  rail.lm71_alpha = r.quantity_or("alpha", dim::dimensionless, 1.0, Range{0.0, 2.0, false, true});
  rail.dynamic_moment = r.boolean_or("dynamic_moment", false);
  rail.interaction_trains = detail::read_interaction_trains(r);  // vehicle_reader.cpp
  rail.interaction_model = r.enum_or("interaction_model", rail_interaction_model_names, RailInteractionModel::Modal);
  if (r.has("interaction_model") && rail.interaction_trains.empty()) {
    r.fail("interaction_model", "says how the interaction_trains cross: give interaction_trains too");
  }
  for (const RailInteractionTrain& t : rail.interaction_trains) {
    if (t.wheel.traction != WheelTraction::FreeRolling) {
      r.fail("interaction_trains", fmt::format("{}: a braked or driven train does not cross at a constant speed: remove "
                                               "its braking or drive_torque for the rail check",
                                               t.source_file));
    }
    if (rail.interaction_model == RailInteractionModel::Modal && is_rigid(t.wheel.law)) {
      r.fail("interaction_trains", fmt::format("{}: rigid wheels (contact = \"rigid\"): the modal interaction model needs "
                                               "compliant ones (\"hertz\", the default, or \"linear\"), or give "
                                               "interaction_model = \"multibody\"",
                                               t.source_file));
    }
  }
  r.finish();
  return rail;
}

void read_integrator(TableReader& t, CaseSpec& spec, bool vehicles) {
  IntegratorOptions& o = spec.integrator;
  o.method = t.enum_or("method", integration_method_names, IntegrationMethod::Adams);
  if (o.method == IntegrationMethod::Exact) {
    // The closed-form modal solution: linear beam, prescribed moving forces, nothing to step.
    if (vehicles) t.fail("method", "\"exact\" is for moving forces; vehicles couple to the beam: use \"adams\" or \"bdf\"");
    if (spec.load && spec.load->kind != MovingSystemKind::Forces) {
      t.fail("method", "\"exact\" is for moving forces ([load] kind = \"force\"); a moving mass couples to the beam: use \"adams\"");
    }
    for (const char* key : {"nonlinear", "linear", "max_order", "anderson_depth"}) {
      if (t.has(key)) t.fail(key, "not used by method = \"exact\" (it does not step in time)");
    }
  }
  const bool implicit = o.method == IntegrationMethod::Bdf || o.method == IntegrationMethod::GeneralizedAlpha;
  if (o.method == IntegrationMethod::GeneralizedAlpha) {
    for (const char* key : {"nonlinear", "max_order", "anderson_depth"}) {
      if (t.has(key)) t.fail(key, "not used by method = \"alpha\" (one-step, second order, Newton)");
    }
  } else if (t.has("rho_infinity")) {
    spec.rho_infinity_ignored = true;  // a warning, not an error: physics_warnings_before
  }
  o.nonlinear = t.enum_or("nonlinear", nonlinear_solver_names,
                          implicit ? NonlinearSolverKind::Newton : NonlinearSolverKind::FixedPoint);
  o.linear = t.enum_or("linear", linear_solver_names, LinearSolverKind::SystemProvided);
  if (o.method == IntegrationMethod::GeneralizedAlpha && o.linear == LinearSolverKind::SparseKlu) {
    t.fail("linear", "method = \"alpha\" solves with the system's structured Newton (\"structured\") or a dense "
                     "Jacobian (\"dense\"), not KLU");
  }
  if (o.method == IntegrationMethod::Bdf && o.nonlinear == NonlinearSolverKind::FixedPoint) {
    t.fail("nonlinear", "BDF is for stiff problems and needs \"newton\"");
  }
  if (t.has("linear") && o.nonlinear != NonlinearSolverKind::Newton) t.fail("linear", "only used with nonlinear = \"newton\"");
  spec.integrator_linear_given = t.has("linear");
  // A mass in continuous contact is a rigid wheel: the structured solve does not model it.
  if (implicit && !spec.integrator_linear_given && spec.load && spec.load->kind == MovingSystemKind::MassContinuous) {
    o.linear = LinearSolverKind::DenseDifferenceQuotient;
  }
  const IntegratorOptions defaults;
  o.rtol = t.quantity_or("rtol", dim::dimensionless, defaults.rtol, Range{0.0, 1.0, false, false});
  o.atol = t.quantity_or("atol", dim::dimensionless, defaults.atol, Range{0.0, 1.0, false, false});
  o.max_step = t.quantity_or("max_step", dim::time, defaults.max_step, Range::positive());
  o.initial_step = t.quantity_or("initial_step", dim::time, defaults.initial_step, Range::positive());
  o.max_order =
      static_cast<int>(t.integer_or("max_order", defaults.max_order, 1, o.method == IntegrationMethod::Adams ? 12 : 5));
  o.anderson_depth = static_cast<int>(t.integer_or("anderson_depth", defaults.anderson_depth, 0, 10));
  o.rho_infinity = t.quantity_or("rho_infinity", dim::dimensionless, defaults.rho_infinity, Range::closed(0.0, 1.0));
  o.max_steps = t.integer_or("max_steps", defaults.max_steps, 1, std::numeric_limits<long long>::max());
  spec.restart_at_nodes = t.boolean_or("restart_at_nodes", true);
  t.finish();
}

void read_output(TableReader& t, OutputSpec& out) {
  out.t_end_s = t.optional_quantity("t_end", dim::time, Range::positive());
  out.after_exit_s = t.optional_quantity("after_exit", dim::time, Range::non_negative());
  if (out.t_end_s && out.after_exit_s) t.fail("after_exit", "give either 't_end' or 'after_exit', not both");
  out.interval_s = t.optional_quantity("interval", dim::time, Range::positive());
  out.samples = static_cast<int>(t.integer_or("samples", 400, 1, 100000000));
  if (out.interval_s && t.has("samples")) t.fail("samples", "give either 'interval' or 'samples', not both");
  out.max_rows = t.integer_or("max_rows", out.max_rows, 1, 1'000'000'000'000LL);
  out.format = t.enum_or("format", history_format_names, HistoryFormat::Csv);
  out.error_estimate = t.boolean_or("error_estimate", false);
  if (t.has("error_estimate_meshes")) out.error_estimate_meshes = static_cast<int>(t.integer_or("error_estimate_meshes", 2, 2, 3));
  out.error_tolerance = t.optional_quantity("error_tolerance", dim::dimensionless, Range::positive());
  t.finish();
}

std::vector<Probe> read_probes(std::vector<TableReader> tables, const CaseSpec& spec, double total) {
  std::vector<Probe> probes;
  for (auto& t : tables) {
    Probe p;
    const toml::node* name = t.node("name");
    if (name == nullptr || !name->is_string()) t.fail_here(": every probe needs a 'name' (a string)");
    p.name = name->as_string()->get();
    const bool identifier = !p.name.empty() && std::all_of(p.name.begin(), p.name.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
    });
    if (!identifier) t.fail("name", "use letters, digits and '_' only (it becomes a CSV column name)");
    for (const auto& other : probes) {
      if (other.name == p.name) t.fail("name", "another probe already has this name");
    }
    p.quantity = t.enum_or("quantity", probe_quantity_names, ProbeQuantity::Deflection);
    const bool on_mass = p.quantity == ProbeQuantity::ContactForce || p.quantity == ProbeQuantity::MassDisplacement;
    if (on_mass) {
      if (!spec.load || spec.load->kind == MovingSystemKind::Forces) {
        t.fail("quantity", "needs a moving mass ([load] kind = \"mass\")");
      }
      if (t.has("x")) t.fail("x", "this quantity belongs to the moving mass, not to a point of the beam");
    } else {
      p.x_m = t.quantity("x", dim::length, Range::non_negative());
      check_inside(t, "x", p.x_m, total);
    }
    if (p.quantity == ProbeQuantity::Moment && spec.integrator.method != IntegrationMethod::Exact) {
      t.fail("quantity", "\"moment\" needs integrator.method = \"exact\" (moving forces on the modal solution)");
    }
    if (t.has("cutoff")) {
      if (p.quantity != ProbeQuantity::Acceleration) t.fail("cutoff", "only for quantity = \"acceleration\"");
      p.cutoff_Hz = t.quantity("cutoff", dim::frequency, Range::positive());
    }
    t.finish();
    probes.push_back(p);
  }
  return probes;
}

CaseSpec read_case(const toml::table& root, const SourceLocation& file) {
  CaseSpec spec;
  TableReader top(root, "", file);
  if (auto info = top.table("case")) {
    spec.info.title = info->string_or("title", "");
    spec.info.description = info->string_or("description", "");
    info->finish();
  }
  if (top.has("mechanism")) {  // a multibody system on rigid ground, no beam: multibody_reader.hpp
    spec.mechanism = detail::read_mechanism_case(top, file, spec.output);
    top.finish();
    return spec;
  }
  auto beam = top.table("beam");
  if (!beam) {
    throw CaseError(file, "", "missing required table [beam] (or [mechanism] for a multibody system on rigid ground)");
  }
  read_beam(*beam, spec.beam, spec.reduction);
  double total = 0.0;
  for (const auto& s : spec.beam.spans) total += s.length_m;
  if (auto f = top.table("foundation")) read_foundations(*f, spec.beam, total);
  if (auto s = top.table("static")) spec.static_loads = read_static(*s, total);
  if (auto m = top.table("modes")) {
    spec.modes.count = static_cast<int>(m->integer_or("count", 10, 1, 10000));
    spec.modes.method = m->enum_or("method", mode_method_names, ModeMethod::Automatic);
    m->finish();
  }
  if (auto l = top.table("load")) spec.load = read_load(*l, spec.info.inputs);
  const bool vehicles = top.has("vehicles");
  if (auto i = top.table("integrator")) {
    read_integrator(*i, spec, vehicles);
  } else {
    const toml::table empty;  // the defaults live in read_integrator, in one place
    TableReader defaults(empty, "integrator", file);
    read_integrator(defaults, spec, vehicles);
  }
  if (auto o = top.table("output")) read_output(*o, spec.output);
  if (auto p = top.table("profile")) {
    spec.profile = detail::read_profile(*p, file);
    if (spec.profile->kind == profile::ProfileKind::File) spec.info.inputs.push_back({p->key_path("file"), spec.profile->file, {}});
  }
  if (top.has("vehicles")) {  // multibody vehicles on the beam: vehicle_reader.hpp
    if (spec.load) top.fail("load", "give either [load] or [[vehicles]], not both");
    spec.vehicles = detail::read_vehicle_case(top, file, spec.beam.spans.front().length_m / 2,
                                              [&](std::vector<TableReader> t) { return read_probes(std::move(t), spec, total); });
    top.finish();
    return spec;
  }
  if (auto r = top.table("rail")) {
    if (spec.load) top.fail("rail", "a [rail] check runs its own trains: give either [load] or [rail], not both");
    spec.rail = read_rail(*r, spec, total);
    for (const auto& t : spec.rail->interaction_trains) spec.info.inputs.push_back({t.key, t.source_file, {}});
  }
  spec.probes = read_probes(top.tables("probes"), spec, total);
  if (spec.rail && !spec.probes.empty()) {
    top.fail("probes", "a [rail] check sets its own probes at rail.deck (acceleration and deflection): remove [[probes]]");
  }
  if (spec.probes.empty() && spec.load) {
    spec.probes.push_back({"midspan", ProbeQuantity::Deflection, spec.beam.spans.front().length_m / 2});
  }
  top.finish();
  return spec;
}

}  // namespace

SimulationSpec make_simulation(const CaseSpec& spec, const std::shared_ptr<const BeamModel>& beam_model) {
  if (!spec.load) {
    throw CaseError(SourceLocation{spec.info.source_file, 0, 0}, "",
                    "no [load] table: nothing moves (add [load] with a speed and a force or a mass)");
  }
  if (!beam_model) throw CaseError(SourceLocation{spec.info.source_file, 0, 0}, "", "make_simulation: no beam (null)");
  const BeamModel& beam = *beam_model;
  check_beam_is_held(spec, beam, false);
  SimulationSpec sim;
  sim.beam = beam_model;  // shared, not copied
  sim.load = *spec.load;
  sim.integrator = spec.integrator;
  sim.reduction = spec.reduction;
  sim.probes = spec.probes;
  sim.restart_at_nodes = spec.restart_at_nodes;
  // Default end: the crossing (last contact point leaves) plus as long again for free vibration.
  const MovingPath& path = sim.load.path;
  double enter = std::numeric_limits<double>::infinity(), leave = 0.0;
  for (double offset : sim.load.offsets()) {
    const double x0 = path.start_m + offset;
    enter = std::min(enter, x0 >= 0.0 ? 0.0 : path.time_at_m(-offset));
    leave = std::max(leave, path.time_at_m(beam.length_m() - offset));
  }
  if (spec.output.t_end_s) {
    sim.t_end_s = *spec.output.t_end_s;
  } else if (std::isfinite(leave)) {
    sim.t_end_s = leave + spec.output.after_exit_s.value_or(leave - std::min(enter, leave));
  } else {
    throw CaseError(SourceLocation{spec.info.source_file, 0, 0}, "output.t_end",
                    ": the moving system never leaves the beam (it stops on it): give output.t_end");
  }
  sim.output_interval_s = spec.output.interval_s.value_or(sim.t_end_s / spec.output.samples);
  check_run_plan(spec, sim.t_end_s, sim.output_interval_s, sim.probes.size(), 1 + 2 * sim.probes.size());
  check_modal_plan(spec, beam);
  check_load_event_plan(spec, beam);
  if (spec.profile) {
    if (sim.load.kind == MovingSystemKind::Forces) {
      throw CaseError(SourceLocation{spec.info.source_file, 0, 0}, "profile",
                      ": moving forces ride over no profile (it is felt by wheels and masses: [load] kind = \"mass\", "
                      "or [[vehicles]])");
    }
    const auto [first, last] = detail::contact_extent(sim);
    sim.road_profile = detail::build_case_profile(spec.profile, first, last, SourceLocation{spec.info.source_file, 0, 0});
  }
  return sim;
}

CaseSpec load_case_from_string(std::string_view toml_text, const std::string& name,
                               const std::vector<std::string>& overrides) {
  const SourceLocation file{name, 0, 0};
  toml::table root;
  try {
    root = toml::parse(toml_text, name);
  } catch (const toml::parse_error& e) {
    const auto& src = e.source();
    throw CaseError(SourceLocation{name, static_cast<int>(src.begin.line), static_cast<int>(src.begin.column)}, "",
                    fmt::format("TOML syntax error: {}", e.description()));
  }
  for (const auto& o : overrides) apply_override(root, o);
  CaseSpec spec = read_case(root, file);
  spec.info.source_file = name;
  spec.info.overrides = overrides;
  // The hash covers the bytes of every file the case read, not their names: an axle or
  // profile CSV edited after a run changes it. (Hashed after the parse: a file edited between
  // the two reads is caught by the next run, not this one.) A case that reads no file keeps
  // the hash of its text and overrides alone.
  std::vector<std::string> hashed = overrides;
  for (CaseInput& in : spec.info.inputs) {
    in.content_hash = file_content_hash(in.path);
    hashed.push_back(fmt::format("\n--input {} {}", in.key, in.content_hash));
  }
  spec.info.content_hash = case_content_hash(toml_text, hashed);
  if (spec.info.title.empty()) spec.info.title = std::filesystem::path(name).stem().string();
  return spec;
}

std::string read_case_text(const std::string& path) {
  // A FIFO or a device (/dev/zero) would block or read forever: only regular files, and only
  // up to a size no case reaches (the shipped ones are under 10 kB).
  constexpr std::uintmax_t max_case_bytes = 16u << 20;
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw CaseError(SourceLocation{path, 0, 0}, "", "cannot open the case file");
  if (!std::filesystem::is_regular_file(status)) {
    throw CaseError(SourceLocation{path, 0, 0}, "", "is not a regular file (a case file is a TOML text file)");
  }
  if (const auto bytes = std::filesystem::file_size(path, ec); !ec && bytes > max_case_bytes) {
    throw CaseError(SourceLocation{path, 0, 0}, "",
                    fmt::format("is {} bytes; a case file is at most {} bytes (16 MiB)", bytes, max_case_bytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CaseError(SourceLocation{path, 0, 0}, "", "cannot open the case file");
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().size() > max_case_bytes) {
    throw CaseError(SourceLocation{path, 0, 0}, "", fmt::format("is larger than {} bytes (16 MiB)", max_case_bytes));
  }
  return text.str();
}

CaseSpec load_case(const std::string& path, const std::vector<std::string>& overrides) {
  return load_case_from_string(read_case_text(path), path, overrides);
}

std::string case_content_hash(std::string_view toml_text, const std::vector<std::string>& overrides) {
  return fnv1a_hex(toml_text, overrides);
}

std::string case_input_hash(std::string_view toml_text, const std::string& name, const std::vector<std::string>& overrides) {
  try {
    return load_case_from_string(toml_text, name, overrides).info.content_hash;
  } catch (const CaseError&) {
    return case_content_hash(toml_text, overrides);
  }
}

}  // namespace vbi
