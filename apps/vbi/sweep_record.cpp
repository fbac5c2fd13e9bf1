#include "sweep_record.hpp"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <string_view>
#include <sstream>

#include <fmt/format.h>

#include "vbi/output/atomic_file.hpp"

namespace vbi::cli {

namespace {
// Version 2 added the checksum line, version 3 the vbi version, version 4 the input files
// (their bytes entered the hash since); older records are not reused (their runs are redone).
constexpr const char* kHeader = "vbi-sweep-run 4";
constexpr const char* kEnd = "end";

}  // namespace

// FNV-1a 64 of the text above the "check" line: an edited value (still well formed) no longer
// matches.
std::string record_checksum(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return fmt::format("{:016x}", h);
}

std::filesystem::path sweep_record_path(const std::filesystem::path& sweep_dir, std::size_t index) {
  return sweep_dir / "runs" / fmt::format("{:06d}.run", index);
}

void remove_sweep_records(const std::filesystem::path& sweep_dir) {
  const std::filesystem::path runs = sweep_dir / "runs";
  std::error_code ec;
  if (!std::filesystem::is_directory(runs, ec)) return;
  std::vector<std::filesystem::path> ours;
  for (const auto& e : std::filesystem::directory_iterator(runs)) {
    // NNNNNN.run as sweep_record_path names them, or .NNNNNN.run.XXXXXX, a temporary of one
    // that write_file_atomically left behind when the writer was killed.
    const std::string name = e.path().filename().string();
    const bool temporary = !name.empty() && name.front() == '.';
    const std::string n = temporary ? name.substr(1) : name;
    const bool digits = n.size() >= 10 && std::all_of(n.begin(), n.begin() + 6, [](char c) { return c >= '0' && c <= '9'; });
    const bool ours_named = digits && n.compare(6, 4, ".run") == 0 && (temporary ? n.size() > 11 && n[10] == '.' : n.size() == 10);
    if (ours_named && e.is_regular_file()) ours.push_back(e.path());
  }
  for (const auto& f : ours) std::filesystem::remove(f);
  if (std::filesystem::is_empty(runs, ec)) std::filesystem::remove(runs, ec);
}

void write_sweep_record(const std::filesystem::path& file, const SweepRecord& r) {
  std::string message = r.message;
  for (char& c : message) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  std::string text =
      fmt::format("{}\nvbi {}\nhash {}\nstatus {}\nmessage {}\n", kHeader, r.vbi_version, r.case_hash, r.status, message);
  for (const auto& in : r.inputs) {
    std::string path = in.path;
    for (char& c : path) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    text += fmt::format("input {} {} {}\n", in.key, in.content_hash, path);
  }
  for (const auto& s : r.scalars) text += fmt::format("scalar {} {:.17g}\n", s.name, s.value);
  text += "check " + record_checksum(text) + "\n";
  text += kEnd;
  text += '\n';
  // Complete or absent (renamed into place); a power loss may leave it empty, which the reader
  // rejects and --resume redoes. The sweep flushes the file system once at its end.
  write_file_atomically(file, text, Durability::Renamed);
}

std::optional<SweepRecord> read_sweep_record(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec) || std::filesystem::file_size(file, ec) > (1u << 20)) return std::nullopt;
  std::ifstream raw(file, std::ios::binary);
  if (!raw) return std::nullopt;
  std::ostringstream whole;
  whole << raw.rdbuf();
  return parse_sweep_record(whole.str());
}

std::optional<SweepRecord> parse_sweep_record(std::string_view text) {
  const auto check_at = text.rfind("\ncheck ");
  if (check_at == std::string::npos) return std::nullopt;
  const auto check_end = text.find('\n', check_at + 1);
  if (check_end == std::string::npos || text.substr(check_end + 1) != std::string(kEnd) + "\n") return std::nullopt;
  if (text.substr(check_at + 7, check_end - check_at - 7) != record_checksum(std::string_view(text).substr(0, check_at + 1))) {
    return std::nullopt;
  }
  std::istringstream in(std::string(text.substr(0, check_at + 1)) + kEnd + "\n");
  std::string line;
  if (!std::getline(in, line) || line != kHeader) return std::nullopt;
  SweepRecord r;
  bool complete = false;
  while (std::getline(in, line)) {
    const auto space = line.find(' ');
    const std::string key = line.substr(0, space);
    const std::string rest = space == std::string::npos ? "" : line.substr(space + 1);
    if (key == "vbi") {
      r.vbi_version = rest;
    } else if (key == "hash") {
      r.case_hash = rest;
    } else if (key == "status") {
      r.status = rest;
    } else if (key == "message") {
      r.message = rest;
    } else if (key == "input") {
      std::istringstream fields(rest);
      CaseInput input;
      if (!(fields >> input.key >> input.content_hash)) return std::nullopt;
      std::getline(fields >> std::ws, input.path);
      r.inputs.push_back(input);
    } else if (key == "scalar") {
      std::istringstream values(rest);
      SummaryScalar s;
      if (!(values >> s.name)) return std::nullopt;
      std::string number;
      if (!(values >> number)) return std::nullopt;
      try {
        std::size_t used = 0;
        s.value = std::stod(number, &used);  // "nan" and "inf" too
        if (used != number.size()) return std::nullopt;
      } catch (const std::exception&) {
        return std::nullopt;
      }
      r.scalars.push_back(s);
    } else if (key == kEnd) {
      complete = true;
      break;
    } else {
      return std::nullopt;
    }
  }
  if (!complete || r.vbi_version.empty() || r.case_hash.empty() || r.status.empty()) return std::nullopt;
  return r;
}

}  // namespace vbi::cli
