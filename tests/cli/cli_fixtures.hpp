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
#include <stdexcept>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

namespace vbi::testing::cli {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr together
};

/// `vbi ARGS`; `environment` ("NAME=value ") goes before it on the shell's command line.
inline Result run_vbi(const std::string& args, const std::string& environment = "") {
  Result r;
  FILE* pipe = popen((environment + std::string(VBI_CLI) + " " + args + " 2>&1").c_str(), "r");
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

using Json = nlohmann::json;

/// A JSON file (summary.json) parsed; throws, naming the file, when it is missing or malformed.
inline Json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error(p.string() + ": cannot open");
  try {
    return Json::parse(in);
  } catch (const Json::parse_error& e) {
    throw std::runtime_error(p.string() + ": not valid JSON: " + e.what());
  }
}

/// The number at `pointer` ("/probes/mid2/min"); throws when it is missing or not a number
/// (null included: a non-finite value).
inline double number_at(const Json& j, const std::string& pointer) {
  const Json& v = j.at(Json::json_pointer(pointer));
  if (!v.is_number()) throw std::runtime_error(pointer + " is " + v.dump() + ", not a number");
  return v.get<double>();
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

/// A path that does not exist yet (a directory or a file to make), in a folder of this test
/// process under the system's temporary directory: two test processes (ctest -j, or two
/// checkouts on one machine) never share one.
inline fs::path fresh(const std::string& prefix, const std::string& name) {
  const fs::path folder = fs::temp_directory_path() / ("v" + std::to_string(::getpid()));
  fs::create_directories(folder);
  const fs::path dir = folder / (prefix + name);
  fs::remove_all(dir);
  return dir;
}

}  // namespace vbi::testing::cli
