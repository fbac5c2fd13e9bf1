#pragma once
// One finished run of a sweep, kept as DIR/runs/<index>.run the moment it completes, so that an
// interrupted or failed sweep can be resumed (vbi sweep --resume) without redoing it. The record
// carries the case's content hash (file bytes and every override, the grid point's included):
// a record made from another version of the case is not reused. A checksum line guards the
// values: a record edited by hand (still well formed) fails it and its run is redone. It names
// the vbi version that made it: a merge of shards refuses records of another version, and
// --resume redoes them.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vbi/output/summary_json.hpp"

namespace vbi::cli {

struct SweepRecord {
  std::string case_hash;
  std::string vbi_version;
  std::string status;  ///< "ok", "failed", ...
  std::string message;
  std::vector<SummaryScalar> scalars;
  /// The files the run's case read, whose bytes case_hash covers ("input KEY HASH PATH" lines).
  std::vector<CaseInput> inputs;
};

[[nodiscard]] std::filesystem::path sweep_record_path(const std::filesystem::path& sweep_dir, std::size_t index);
/// Removes the run records vbi wrote in DIR/runs/ (NNNNNN.run and their temporaries) and the
/// folder if nothing else is left in it: a user's own file there survives --force.
void remove_sweep_records(const std::filesystem::path& sweep_dir);
/// Written atomically (renamed into place, not flushed: see Durability::Renamed); values at
/// 17 significant digits (they read back bit for bit).
void write_sweep_record(const std::filesystem::path& file, const SweepRecord& record);
/// nullopt when the file is missing, is not a complete record, or fails its checksum.
[[nodiscard]] std::optional<SweepRecord> read_sweep_record(const std::filesystem::path& file);
/// The same for a record's text (fuzzed: tests/fuzz/case_loader_fuzz.cpp).
[[nodiscard]] std::optional<SweepRecord> parse_sweep_record(std::string_view text);

/// FNV-1a 64 of a text, hex: the "check" line of a record or a shard plan.
[[nodiscard]] std::string record_checksum(std::string_view text);

}  // namespace vbi::cli
