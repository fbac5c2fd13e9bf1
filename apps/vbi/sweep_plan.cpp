#include "sweep_plan.hpp"

#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "sweep_record.hpp"
#include "vbi/case/load_case.hpp"
#include "vbi/output/atomic_file.hpp"
#include "vbi/version.hpp"

namespace vbi::cli {

namespace {
constexpr const char* kHeader = "vbi-sweep-plan 1";

std::string joined(const std::vector<std::string>& texts) {
  std::string s;
  for (const auto& t : texts) s += (s.empty() ? "" : " ") + t;
  return s.empty() ? "(none)" : s;
}

bool one_line(const std::string& s) { return s.find_first_of("\r\n") == std::string::npos; }
}  // namespace

bool SweepPlan::same_sweep(const SweepPlan& other) const {
  return case_hash == other.case_hash && set == other.set && vary == other.vary && points == other.points &&
         shards == other.shards;
}

std::string SweepPlan::difference(const SweepPlan& other) const {
  if (vary != other.vary) return fmt::format("--vary {} against {}", joined(vary), joined(other.vary));
  if (set != other.set) return fmt::format("--set {} against {}", joined(set), joined(other.set));
  if (shards != other.shards) return fmt::format("{} shards against {}", shards, other.shards);
  if (case_hash != other.case_hash) {
    return fmt::format("another version of the case ({} hash {} against {})", case_path, case_hash, other.case_hash);
  }
  if (points != other.points) return fmt::format("{} points against {}", points, other.points);
  if (shard != other.shard) return fmt::format("shard {} against {}", shard_text(), other.shard_text());
  return "no difference";
}

SweepPlan make_sweep_plan(const std::string& case_path, const std::string& case_text, const std::vector<std::string>& set,
                          const std::vector<std::string>& vary, const SweepShard& shard) {
  std::vector<SweepAxis> axes;
  for (const auto& v : vary) axes.push_back(parse_sweep_axis(v));
  SweepPlan p;
  p.vbi_version = version();
  std::error_code ec;
  const auto absolute = std::filesystem::absolute(case_path, ec);
  p.case_path = ec ? case_path : absolute.lexically_normal().string();
  p.case_hash = case_input_hash(case_text, case_path, set);  // with the bytes of the files it reads
  p.set = set;
  p.vary = vary;
  p.points = SweepGrid(std::move(axes)).size();
  p.shard = shard.k;
  p.shards = shard.n;
  return p;
}

void write_sweep_plan(const std::filesystem::path& file, const SweepPlan& p) {
  for (const auto* s : {&p.case_path}) {
    if (!one_line(*s)) throw std::runtime_error("a shard's case path cannot hold a line break");
  }
  std::string text = fmt::format("{}\nvbi {}\ncase {}\nhash {}\npoints {}\nshard {}\n", kHeader, p.vbi_version,
                                 p.case_path, p.case_hash, p.points, p.shard_text());
  for (const auto& s : p.set) text += "set " + s + "\n";
  for (const auto& v : p.vary) text += "vary " + v + "\n";
  text += "check " + record_checksum(text) + "\nend\n";
  write_file_atomically(file, text);
}

std::optional<SweepPlan> read_sweep_plan(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec) || std::filesystem::file_size(file, ec) > (1u << 20)) return std::nullopt;
  std::ifstream in(file, std::ios::binary);
  std::ostringstream whole;
  whole << in.rdbuf();
  return parse_sweep_plan(whole.str());
}

std::optional<SweepPlan> parse_sweep_plan(std::string_view view) {
  const std::string text(view);
  const auto check_at = text.rfind("\ncheck ");
  if (check_at == std::string::npos || !text.ends_with("\nend\n")) return std::nullopt;
  const auto check_end = text.find('\n', check_at + 1);
  if (text.substr(check_at + 7, check_end - check_at - 7) != record_checksum(text.substr(0, check_at + 1))) {
    return std::nullopt;
  }
  std::istringstream lines(text.substr(0, check_at + 1));
  std::string line;
  if (!std::getline(lines, line) || line != kHeader) return std::nullopt;
  SweepPlan p;
  try {
    while (std::getline(lines, line)) {
      const auto space = line.find(' ');
      const std::string key = line.substr(0, space);
      const std::string rest = space == std::string::npos ? "" : line.substr(space + 1);
      if (key == "vbi") {
        p.vbi_version = rest;
      } else if (key == "case") {
        p.case_path = rest;
      } else if (key == "hash") {
        p.case_hash = rest;
      } else if (key == "points") {
        p.points = std::stoul(rest);
      } else if (key == "shard") {
        const SweepShard s = parse_sweep_shard(rest);
        p.shard = s.k;
        p.shards = s.n;
      } else if (key == "set") {
        p.set.push_back(rest);
      } else if (key == "vary") {
        p.vary.push_back(rest);
      } else {
        return std::nullopt;
      }
    }
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (p.vbi_version.empty() || p.case_path.empty() || p.case_hash.empty() || p.vary.empty()) return std::nullopt;
  return p;
}

}  // namespace vbi::cli
