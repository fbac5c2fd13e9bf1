#include "axle_file.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "vbi/case/case_error.hpp"
#include "vbi/echo.hpp"

namespace vbi::detail {

namespace {

std::string trimmed(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

double number_at(const std::string& text, const std::string& file, int line, int column, const char* column_name) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v)) {
    throw CaseError(SourceLocation{file, line, column}, "",
                    fmt::format("{} = \"{}\": expected a finite number", column_name, echo(text)));
  }
  return v;
}

}  // namespace

Train read_axle_file(const std::string& path, const std::string& case_file) {
  std::filesystem::path p(path);
  if (p.is_relative()) p = std::filesystem::path(case_file).parent_path() / p;
  const std::string file = p.lexically_normal().string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec)) {
    throw CaseError(SourceLocation{file, 0, 0}, "", "cannot open the axle file (a CSV with columns x_m,force_N)");
  }
  constexpr std::uintmax_t max_bytes = 16u << 20;
  if (std::filesystem::file_size(p, ec) > max_bytes) {
    throw CaseError(SourceLocation{file, 0, 0}, "", "is larger than 16 MiB: no train has that many axles");
  }
  std::ifstream in(p, std::ios::binary);
  if (!in) throw CaseError(SourceLocation{file, 0, 0}, "", "cannot open the axle file");
  Train train;
  train.name = p.stem().string();
  train.source_file = file;
  std::string line;
  int number = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++number;
    // A spreadsheet's UTF-8 byte-order mark before the header is not part of it.
    if (number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    const std::string t = trimmed(line);
    if (t.empty() || t.front() == '#') continue;
    const auto comma = t.find(',');
    const std::string a = trimmed(std::string_view(t).substr(0, comma));
    const std::string b = comma == std::string::npos ? std::string() : trimmed(std::string_view(t).substr(comma + 1));
    if (!header) {
      if (a != "x_m" || b != "force_N") {
        throw CaseError(SourceLocation{file, number, 1}, "",
                        fmt::format("header \"{}\": expected \"x_m,force_N\" (distance behind the first axle in m, "
                                    "axle force in N)", echo(t)));
      }
      header = true;
      continue;
    }
    if (comma == std::string::npos || b.find(',') != std::string::npos) {
      throw CaseError(SourceLocation{file, number, 1}, "", fmt::format("\"{}\": expected two columns, x_m,force_N", echo(t)));
    }
    const double x = number_at(a, file, number, 1, "x_m");
    const double f = number_at(b, file, number, static_cast<int>(comma) + 2, "force_N");
    if (x < 0.0) throw CaseError(SourceLocation{file, number, 1}, "", fmt::format("x_m = {}: must be >= 0", echo(a)));
    if (!train.axles.empty() && x < train.axles.back().behind_first_m) {
      throw CaseError(SourceLocation{file, number, 1}, "",
                      fmt::format("x_m = {}: the axles must be in order, each at least as far behind as the one "
                                  "before ({})", a, train.axles.back().behind_first_m));
    }
    if (!(f > 0.0)) {
      throw CaseError(SourceLocation{file, number, static_cast<int>(comma) + 2}, "",
                      fmt::format("force_N = {}: must be > 0", b));
    }
    train.axles.push_back({x, f});
  }
  if (!header) throw CaseError(SourceLocation{file, 0, 0}, "", "is empty: expected a header x_m,force_N and axles");
  if (train.axles.empty()) throw CaseError(SourceLocation{file, number, 0}, "", "has no axles after its header");
  if (train.axles.front().behind_first_m != 0.0) {
    // The distances count from the first axle: shift so that it is at 0.
    const double first = train.axles.front().behind_first_m;
    for (auto& axle : train.axles) axle.behind_first_m -= first;
  }
  return train;
}

}  // namespace vbi::detail
