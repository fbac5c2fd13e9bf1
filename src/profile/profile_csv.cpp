// read_profile_csv (vbi/profile/sampled_profile.hpp): `x_m,z_m`, then one `x,z` row per line.
#include <charconv>
#include "profile_format.hpp"
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "vbi/echo.hpp"
#include "vbi/profile/sampled_profile.hpp"

namespace vbi::profile {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

using detail::number;

[[noreturn]] void fail(const std::string& path, std::size_t line, const std::string& problem) {
  throw std::runtime_error(path + ":" + std::to_string(line) + ": " + problem);
}

double parse_number(std::string_view field, const char* column, const std::string& path, std::size_t line) {
  field = trim(field);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  if (ec != std::errc() || end != field.data() + field.size() || !std::isfinite(v))
    fail(path, line, std::string(column) + " = \"" + echo(field) + "\" is not a finite number");
  return v;
}

}  // namespace

ProfilePoints read_profile_csv(const std::string& path) {
  // The case file's rules: a regular file (a FIFO would block, /dev/zero read forever) of at
  // most 64 MiB (a measured track at 1 cm over 100 km is ~40 MB).
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::runtime_error(path + ": " + (std::filesystem::exists(path, ec) ? "is not a regular file (a profile is a CSV text file)"
                                                                                : "cannot open the profile file"));
  }
  constexpr std::uintmax_t max_bytes = 64u << 20;
  if (std::filesystem::file_size(path, ec) > max_bytes) {
    throw std::runtime_error(path + ": is larger than 64 MiB; a profile CSV is at most that (resample it)");
  }
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the profile file");
  std::string text;
  std::size_t line = 0;
  if (!std::getline(in, text)) fail(path, 1, "empty file: expected the header x_m,z_m");
  // A spreadsheet's UTF-8 byte-order mark before the header is not part of it.
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  ++line;
  if (trim(text) != "x_m,z_m") fail(path, line, "header \"" + echo(trim(text)) + "\": expected x_m,z_m");
  ProfilePoints out;
  while (std::getline(in, text)) {
    ++line;
    const std::string_view row = trim(text);
    if (row.empty()) continue;
    const auto comma = row.find(',');
    if (comma == std::string_view::npos || row.find(',', comma + 1) != std::string_view::npos)
      fail(path, line, "\"" + echo(row) + "\": expected two fields x_m,z_m");
    const double x = parse_number(row.substr(0, comma), "x_m", path, line);
    const double z = parse_number(row.substr(comma + 1), "z_m", path, line);
    if (!out.x_m.empty() && !(x > out.x_m.back()))
      fail(path, line, "x_m = " + echo(trim(row.substr(0, comma))) + " does not exceed the previous x_m (" +
                           number(out.x_m.back()) + "): x must increase strictly");
    out.x_m.push_back(x);
    out.z_m.push_back(z);
  }
  if (out.x_m.size() < 4)
    fail(path, line, std::to_string(out.x_m.size()) + " data rows: a cubic spline needs at least 4");
  return out;
}

}  // namespace vbi::profile
