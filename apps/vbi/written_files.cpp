#include "written_files.hpp"

#include <sys/stat.h>

#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "vbi/output/atomic_file.hpp"

namespace vbi::cli {
namespace {

namespace fs = std::filesystem;

struct Stamp {
  long long size = -1;
  long long mtime_ns = -1;
  bool operator==(const Stamp&) const = default;
};

// -1, -1 when the file is not there.
Stamp stamp_of(const fs::path& file) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) return {};
  return {static_cast<long long>(st.st_size),
          static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + static_cast<long long>(st.st_mtim.tv_nsec)};
}

// A line that does not parse is skipped: the file is then not vbi's, which errs on the side of
// keeping it.
std::map<std::string, Stamp> read_list(const fs::path& dir) {
  std::map<std::string, Stamp> out;
  std::ifstream in(dir / kWrittenFilesName);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line.front() == '#') continue;
    std::istringstream fields(line);
    Stamp s;
    std::string name;
    if (fields >> s.size >> s.mtime_ns && std::getline(fields >> std::ws, name) && !name.empty()) out[name] = s;
  }
  return out;
}

}  // namespace

std::vector<std::string> foreign_files(const fs::path& dir, const std::vector<std::string>& names) {
  const auto list = read_list(dir);
  std::vector<std::string> out;
  for (const auto& name : names) {
    const Stamp now = stamp_of(dir / name);
    if (now.size < 0) continue;  // not there: nothing to replace
    const auto it = list.find(name);
    if (it == list.end() || !(it->second == now)) out.push_back(name);
  }
  return out;
}

void record_written(const fs::path& dir, const std::vector<std::string>& names) {
  auto list = read_list(dir);
  for (const auto& name : names) {
    const Stamp s = stamp_of(dir / name);
    if (s.size >= 0) list[name] = s;
  }
  std::string text = "# vbi: the files vbi wrote here (size, modification time in ns, name); it replaces only these\n";
  for (const auto& [name, s] : list) text += fmt::format("{} {} {}\n", s.size, s.mtime_ns, name);
  write_file_atomically(dir / kWrittenFilesName, text);
}

bool refuse_foreign(const fs::path& dir, const std::vector<std::string>& names, bool force) {
  if (force) return false;
  const auto foreign = foreign_files(dir, names);
  if (foreign.empty()) return false;
  fmt::print(stderr,
             "error: {} was not written by vbi, or was changed since (it is not in {}); vbi replaces only its own "
             "files: move it, or use --force to replace it\n",
             (dir / foreign.front()).string(), kWrittenFilesName);
  return true;
}

}  // namespace vbi::cli
