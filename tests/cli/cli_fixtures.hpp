#pragma once
// Running the vbi executable from a test and reading what it wrote.

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>

namespace vbi::testing::cli {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr together
};

inline Result run_vbi(const std::string& args) {
  Result r;
  FILE* pipe = popen((std::string(VBI_CLI) + " " + args + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe) != nullptr) r.output += buffer.data();
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The first number after "key": at or after `from` in a JSON text (NaN if there is none).
inline double json_number(const std::string& json, const std::string& key, std::size_t from = 0) {
  const std::string quoted = "\"" + key + "\": ";
  for (auto at = json.find(quoted, std::min(from, json.size())); at != std::string::npos;
       at = json.find(quoted, at + 1)) {
    const char* start = json.c_str() + at + quoted.size();
    char* end = nullptr;
    const double v = std::strtod(start, &end);
    if (end != start) return v;
  }
  return std::nan("");
}

/// history.csv as columns by name.
inline std::map<std::string, std::vector<double>> read_history(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) names.push_back(name);
  std::map<std::string, std::vector<double>> columns;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    for (std::size_t i = 0; i < names.size() && std::getline(row, cell, ','); ++i) {
      columns[names[i]].push_back(std::strtod(cell.c_str(), nullptr));
    }
  }
  return columns;
}

inline std::string case_path(const char* name) { return std::string(VBI_SOURCE_DIR) + "/cases/" + name; }

/// An empty directory under the system's temporary directory.
inline fs::path fresh(const std::string& prefix, const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / (prefix + name);
  fs::remove_all(dir);
  return dir;
}

}  // namespace vbi::testing::cli
