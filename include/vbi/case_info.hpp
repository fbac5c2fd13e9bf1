#pragma once
// Where a result came from: the case file, its title, a hash of its bytes and the overrides.
// Results (summary.json, sweep records) carry it; the case loader fills it.

#include <string>
#include <vector>

namespace vbi {

/// A file the case reads besides itself (an axle CSV, a profile CSV), by the key that names it.
struct CaseInput {
  std::string key;           ///< "load.axles", "profile.file"
  std::string path;          ///< as resolved against the case file's folder
  std::string content_hash;  ///< FNV-1a 64 of its bytes, hex
};

struct CaseInfo {
  std::string title;
  std::string description;
  std::string source_file;     ///< path as given
  /// FNV-1a 64 of the file bytes, the overrides and the bytes of every input file, hex: two
  /// runs with the same hash read the same inputs (an edited axle file changes it).
  std::string content_hash;
  std::vector<std::string> overrides;  ///< the --set KEY=VALUE texts, in order
  std::vector<CaseInput> inputs;       ///< the files the case read, in the order read
};

}  // namespace vbi
