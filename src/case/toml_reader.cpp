#include "toml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "vbi/echo.hpp"

namespace vbi {

CaseError::CaseError(SourceLocation where, std::string key_path, std::string message)
    : std::runtime_error([&] {
        std::string loc = where.file;
        if (where.line > 0) loc += fmt::format(":{}:{}", where.line, where.column);
        // Bounded and escaped: the message may quote a line of binary junk or a megabyte.
        return bounded_message(key_path.empty() ? fmt::format("{}: {}", loc, message)
                                                : fmt::format("{}: {}{}", loc, key_path, message));
      }()),
      where_(std::move(where)),
      key_path_(std::move(key_path)),
      message_(std::move(message)) {}

}  // namespace vbi

namespace vbi::detail {
namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string fmt_number(double v) { return fmt::format("{}", v); }

}  // namespace

bool Range::contains(double v) const {
  if (std::isnan(v)) return false;
  const bool lo = min_inclusive ? v >= min : v > min;
  const bool hi = max_inclusive ? v <= max : v < max;
  return lo && hi;
}

std::string Range::describe() const {
  const bool has_min = std::isfinite(min);
  const bool has_max = std::isfinite(max);
  if (has_min && has_max) {
    return fmt::format("must lie in {}{}, {}{}", min_inclusive ? "[" : "(", fmt_number(min), fmt_number(max),
                       max_inclusive ? "]" : ")");
  }
  if (has_min) return fmt::format("must be {} {}", min_inclusive ? ">=" : ">", fmt_number(min));
  if (has_max) return fmt::format("must be {} {}", max_inclusive ? "<=" : "<", fmt_number(max));
  return "must be a finite number";
}

SourceLocation location_of(const toml::node& node, const SourceLocation& fallback) {
  const auto& src = node.source();
  SourceLocation loc = fallback;
  if (src.path && !src.path->empty()) loc.file = *src.path;
  if (src.begin.line > 0 && loc.file.rfind("--set", 0) != 0) {
    loc.line = static_cast<int>(src.begin.line);
    loc.column = static_cast<int>(src.begin.column);
  } else {
    loc.line = 0;
    loc.column = 0;
  }
  return loc;
}

std::string value_text(const toml::node& node) {
  std::string text;
  if (const auto* str = node.as_string()) {
    text = fmt::format("\"{}\"", echo(str->get()));
  } else if (const auto* f = node.as_floating_point()) {
    text = fmt::format("{}", f->get());  // shortest form that reads back: -50.47, not -50.469999...
  } else if (const auto* array = node.as_array()) {
    text = "[";
    for (std::size_t i = 0; i < array->size(); ++i) text += (i ? ", " : "") + value_text(*array->get(i));
    text += "]";
  } else {
    std::ostringstream out;
    node.visit([&out](const auto& v) { out << v; });
    text = out.str();
  }
  if (text.size() > 60) {
    text.resize(57);
    text += "...";
  }
  return text;
}

TableReader::TableReader(const toml::table& table, std::string path, SourceLocation file)
    : table_(&table), path_(std::move(path)), file_(std::move(file)) {}

std::string TableReader::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
}

const toml::node* TableReader::use(std::string_view key) {
  used_.emplace_back(key);
  return table_->get(key);
}

const toml::node* TableReader::node(std::string_view key) { return use(key); }

void TableReader::fail(std::string_view key, const std::string& message) const {
  if (const toml::node* n = table_->get(key)) fail_node(*n, key_path(key), message);
  throw CaseError(location_of(*table_, file_), key_path(key), message);
}

void TableReader::fail_here(const std::string& message) const {
  throw CaseError(location_of(*table_, file_), path_, message);
}

void TableReader::fail_node(const toml::node& n, const std::string& key_path, const std::string& message) const {
  throw CaseError(location_of(n, file_), key_path, fmt::format(" = {}: {}", value_text(n), message));
}

double TableReader::number_from(const toml::node& n, const std::string& path, units::Dimension d, Range r) const {
  double value = 0.0;
  if (const auto* f = n.as_floating_point()) {
    value = f->get();
  } else if (const auto* i = n.as_integer()) {
    value = static_cast<double>(i->get());
  } else if (const auto* s = n.as_string()) {
    try {
      value = units::parse_as(s->get(), d);
    } catch (const units::UnitError& e) {
      fail_node(n, path, e.what());
    }
  } else {
    fail_node(n, path,
              fmt::format("expected {} as a number in {} or a string with a unit", units::describe(d),
                          units::si_unit(d)));
  }
  if (!std::isfinite(value)) fail_node(n, path, "must be a finite number");
  if (!r.contains(value)) {
    const std::string unit = units::si_unit(d);
    fail_node(n, path, unit == "1" ? r.describe() : fmt::format("{} (in {})", r.describe(), unit));
  }
  return value;
}

double TableReader::quantity(std::string_view key, units::Dimension d, Range r) {
  const toml::node* n = use(key);
  if (n == nullptr) {
    fail_here(fmt::format(": missing required key '{}' ({} in {})", key, units::describe(d), units::si_unit(d)));
  }
  return number_from(*n, key_path(key), d, r);
}

std::optional<double> TableReader::optional_quantity(std::string_view key, units::Dimension d, Range r) {
  const toml::node* n = use(key);
  if (n == nullptr) return std::nullopt;
  return number_from(*n, key_path(key), d, r);
}

double TableReader::quantity_or(std::string_view key, units::Dimension d, double fallback, Range r) {
  return optional_quantity(key, d, r).value_or(fallback);
}

std::vector<double> TableReader::quantity_list(std::string_view key, units::Dimension d, Range r) {
  std::vector<double> out;
  const toml::node* n = use(key);
  if (n == nullptr) return out;
  if (const auto* a = n->as_array()) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      out.push_back(number_from(*a->get(i), fmt::format("{}[{}]", key_path(key), i), d, r));
    }
    return out;
  }
  out.push_back(number_from(*n, key_path(key), d, r));
  return out;
}

long long TableReader::integer_or(std::string_view key, long long fallback, long long min, long long max) {
  const toml::node* n = use(key);
  if (n == nullptr) return fallback;
  const auto* i = n->as_integer();
  if (i == nullptr) fail_node(*n, key_path(key), "expected an integer");
  const long long v = i->get();
  if (v < min || v > max) {
    fail_node(*n, key_path(key),
              max == std::numeric_limits<long long>::max() ? fmt::format("must be >= {}", min)
                                                           : fmt::format("must lie in [{}, {}]", min, max));
  }
  return v;
}

bool TableReader::boolean_or(std::string_view key, bool fallback) {
  const toml::node* n = use(key);
  if (n == nullptr) return fallback;
  const auto* b = n->as_boolean();
  if (b == nullptr) fail_node(*n, key_path(key), "expected true or false");
  return b->get();
}

std::string TableReader::string_or(std::string_view key, std::string fallback) {
  const toml::node* n = use(key);
  if (n == nullptr) return fallback;
  const auto* s = n->as_string();
  if (s == nullptr) fail_node(*n, key_path(key), "expected a string");
  return s->get();
}

std::string TableReader::choice_or(std::string_view key, const std::vector<std::string>& choices,
                                   std::string fallback) {
  const toml::node* n = table_->get(key);
  std::string value = string_or(key, std::move(fallback));
  if (std::find(choices.begin(), choices.end(), value) == choices.end()) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
    fail_node(*n, key_path(key), fmt::format("expected one of {}", list));
  }
  return value;
}

std::optional<TableReader> TableReader::table(std::string_view key) {
  const toml::node* n = use(key);
  if (n == nullptr) return std::nullopt;
  const auto* t = n->as_table();
  if (t == nullptr) fail_node(*n, key_path(key), "expected a table");
  return TableReader(*t, key_path(key), file_);
}

std::vector<TableReader> TableReader::tables(std::string_view key) {
  std::vector<TableReader> out;
  const toml::node* n = use(key);
  if (n == nullptr) return out;
  if (const auto* t = n->as_table()) {  // a single table is a list of one
    out.emplace_back(*t, key_path(key), file_);
    return out;
  }
  const auto* a = n->as_array();
  if (a == nullptr) fail_node(*n, key_path(key), "expected an array of tables ([[...]])");
  for (std::size_t i = 0; i < a->size(); ++i) {
    const auto* t = a->get(i)->as_table();
    const std::string path = fmt::format("{}[{}]", key_path(key), i);
    if (t == nullptr) fail_node(*a->get(i), path, "expected a table");
    out.emplace_back(*t, path, file_);
  }
  return out;
}

std::string closest_match(std::string_view name, const std::vector<std::string>& candidates) {
  std::string suggestion;
  std::size_t best = 3;  // suggest only close matches
  for (const auto& known : candidates) {
    const std::size_t d = edit_distance(name, known);
    if (d < best || (d == best && suggestion.empty() && d <= name.size() / 2)) {
      best = d;
      suggestion = known;
    }
  }
  return suggestion;
}

void TableReader::finish() const {
  for (const auto& [key, value] : *table_) {
    const std::string_view name = key.str();
    if (std::find(used_.begin(), used_.end(), name) != used_.end()) continue;
    const std::string suggestion = closest_match(name, used_);
    std::string known_list;
    for (const auto& k : used_) known_list += (known_list.empty() ? "" : ", ") + k;
    const std::string message =
        suggestion.empty() ? fmt::format(": unknown key (known keys here: {})", known_list)
                           : fmt::format(": unknown key; did you mean '{}'?", suggestion);
    SourceLocation loc = location_of(value, file_);
    const auto& key_source = key.source();
    if (loc.line > 0 && key_source.begin.line > 0) {
      loc.line = static_cast<int>(key_source.begin.line);
      loc.column = static_cast<int>(key_source.begin.column);
    }
    throw CaseError(loc, key_path(name), message);
  }
}

}  // namespace vbi::detail
