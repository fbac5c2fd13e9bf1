#include "vbi/case/sweep_grid.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "vbi/units/quantity.hpp"

namespace vbi {

SweepAxis parse_sweep_axis(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw std::invalid_argument(fmt::format("--vary {}: expected KEY=START:STOP:COUNT or KEY=v1,v2,...", text));
  }
  SweepAxis v;
  v.key = text.substr(0, eq);
  const std::string spec = text.substr(eq + 1);
  auto as_number = [&](const std::string& s) {
    try {
      return units::parse_quantity(s);
    } catch (const units::UnitError& e) {
      throw std::invalid_argument(fmt::format("--vary {}: {}", text, e.what()));
    }
  };
  if (std::count(spec.begin(), spec.end(), ':') == 2) {
    const auto c1 = spec.find(':'), c2 = spec.rfind(':');
    const units::Quantity a = as_number(spec.substr(0, c1));
    const units::Quantity b = as_number(spec.substr(c1 + 1, c2 - c1 - 1));
    const std::string count_text = spec.substr(c2 + 1);
    char* end = nullptr;
    const long count = std::strtol(count_text.c_str(), &end, 10);
    if (end == count_text.c_str() || *end != '\0' || count < 1) {
      throw std::invalid_argument(fmt::format("--vary {}: COUNT must be an integer >= 1 (got \"{}\")", text, count_text));
    }
    if (count > max_sweep_points) {
      throw std::invalid_argument(fmt::format("--vary {}: COUNT {} is more than a sweep runs (at most {})", text,
                                              count_text, max_sweep_points));
    }
    if (!(a.dimension == b.dimension)) throw std::invalid_argument(fmt::format("--vary {}: START and STOP differ in dimension", text));
    const bool integral = spec.substr(0, c2).find_first_of(".eE ") == std::string::npos;
    for (long i = 0; i < count; ++i) {
      const double x = count == 1 ? a.value_si : a.value_si + (b.value_si - a.value_si) * static_cast<double>(i) / static_cast<double>(count - 1);
      v.numeric.push_back(x);
      if (integral && std::abs(x - std::round(x)) < 1e-9) {
        v.values.push_back(fmt::format("{}", static_cast<long long>(std::llround(x))));
      } else if (a.dimension == units::dim::dimensionless) {
        v.values.push_back(fmt::format("{:.17g}", x));
      } else {
        v.values.push_back(fmt::format("\"{:.17g} {}\"", x, units::si_unit(a.dimension)));
      }
    }
  } else {
    std::size_t start = 0;
    while (start <= spec.size()) {
      const auto comma = spec.find(',', start);
      const std::string item = spec.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      if (item.empty()) throw std::invalid_argument(fmt::format("--vary {}: empty value in the list", text));
      const units::Quantity q = as_number(item);
      v.numeric.push_back(q.value_si);
      v.values.push_back(item.find(' ') == std::string::npos ? item : "\"" + item + "\"");
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  if (v.values.empty()) throw std::invalid_argument(fmt::format("--vary {}: no values", text));
  return v;
}

SweepGrid::SweepGrid(std::vector<SweepAxis> axes) : axes_(std::move(axes)) {
  if (axes_.empty()) throw std::invalid_argument("a sweep needs at least one varied key");
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (axes_[i].key == axes_[j].key) {
        throw std::invalid_argument(fmt::format("--vary {} is given twice: vary each key once (a list of values, or "
                                                "START:STOP:COUNT)",
                                                axes_[i].key));
      }
    }
  }
  size_ = 1;
  for (const SweepAxis& a : axes_) {
    if (a.values.empty() || a.values.size() != a.numeric.size()) {
      throw std::invalid_argument(fmt::format("sweep key {}: no values", a.key));
    }
    size_ *= a.values.size();
    if (size_ > static_cast<std::size_t>(max_sweep_points)) {
      throw std::invalid_argument(fmt::format("the --vary grid has more than {} points; split the sweep", max_sweep_points));
    }
  }
}

std::vector<std::size_t> SweepGrid::digits(std::size_t index) const {
  std::vector<std::size_t> d(axes_.size(), 0);
  for (std::size_t k = axes_.size(); k-- > 0;) {
    d[k] = index % axes_[k].values.size();
    index /= axes_[k].values.size();
  }
  return d;
}

std::vector<std::string> SweepGrid::overrides(std::size_t index) const {
  const auto d = digits(index);
  std::vector<std::string> out;
  out.reserve(axes_.size());
  for (std::size_t k = 0; k < axes_.size(); ++k) out.push_back(axes_[k].key + "=" + axes_[k].values[d[k]]);
  return out;
}

std::vector<double> SweepGrid::numeric(std::size_t index) const {
  const auto d = digits(index);
  std::vector<double> out;
  out.reserve(axes_.size());
  for (std::size_t k = 0; k < axes_.size(); ++k) out.push_back(axes_[k].numeric[d[k]]);
  return out;
}

SweepShard parse_sweep_shard(const std::string& text) {
  const auto slash = text.find('/');
  auto number = [&](const std::string& s) -> long {
    long v = -1;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);  // digits only: no sign, no space
    if (ec != std::errc() || end != s.data() + s.size() || v < 1 || v > max_sweep_points) return -1;
    return v;
  };
  const long k = slash == std::string::npos ? -1 : number(text.substr(0, slash));
  const long n = slash == std::string::npos ? -1 : number(text.substr(slash + 1));
  if (k < 1 || n < 1 || k > n) {
    throw std::invalid_argument(fmt::format(
        "--shard {}: expected K/N with 1 <= K <= N (K counts from 1: the shards of 4 are 1/4 ... 4/4)", text));
  }
  return {static_cast<std::size_t>(k), static_cast<std::size_t>(n)};
}

}  // namespace vbi
