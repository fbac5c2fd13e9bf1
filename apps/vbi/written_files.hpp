#pragma once
// What vbi wrote in a result directory: DIR/.vbi-written, one line per file, "SIZE MTIME_NS
// NAME", rewritten whole after each write. A command that replaces files it does not refuse
// outright (--resume's sweep.csv, stats.csv and the rail report; vbi plot's figures, which
// scripts/vbi-plot records in the same format) replaces only files listed there with the size
// and modification time they had when vbi wrote them: a user's own file of that name, or
// vbi's file edited since, is refused unless --force.

#include <filesystem>
#include <string>
#include <vector>

namespace vbi::cli {

inline constexpr const char* kWrittenFilesName = ".vbi-written";

/// Names among `names` that exist in `dir` but are not vbi's as it left them.
[[nodiscard]] std::vector<std::string> foreign_files(const std::filesystem::path& dir,
                                                     const std::vector<std::string>& names);

/// Records `names` (files in `dir` just written) in DIR/.vbi-written. Throws
/// std::runtime_error when the list cannot be written.
void record_written(const std::filesystem::path& dir, const std::vector<std::string>& names);

/// True (and says so on stderr) when one of `names` is foreign and `force` is off.
[[nodiscard]] bool refuse_foreign(const std::filesystem::path& dir, const std::vector<std::string>& names, bool force);

}  // namespace vbi::cli
