#pragma once
// TOML case file → CaseSpec. Throws CaseError (file:line:column, key path, value, what
// was expected). Nothing is written anywhere.

#include <string>
#include <string_view>
#include <vector>

#include "vbi/case/case_error.hpp"
#include "vbi/case/case_spec.hpp"

namespace vbi {

/// `overrides` are "dotted.key=VALUE" texts (the CLI's --set); VALUE is TOML
/// (8, 1.5e-3, "37 km/h", true, [1, 2]) or, if it does not parse as TOML, a string.
[[nodiscard]] CaseSpec load_case(const std::string& path, const std::vector<std::string>& overrides = {});

/// Same, from text already in memory (`name` is used in messages as the file).
[[nodiscard]] CaseSpec load_case_from_string(std::string_view toml_text, const std::string& name,
                                             const std::vector<std::string>& overrides = {});

/// The bytes of a case file, with load_case's checks (a regular file, at most 16 MiB). Throws
/// CaseError naming the file.
[[nodiscard]] std::string read_case_text(const std::string& path);

/// FNV-1a 64 (hex) of that text with those overrides alone: CaseInfo::content_hash of a case
/// that reads no other file. A case that reads files (axles, a profile) hashes their bytes
/// too: use case_input_hash for anything that stands for "the same inputs".
[[nodiscard]] std::string case_content_hash(std::string_view toml_text, const std::vector<std::string>& overrides);

/// CaseInfo::content_hash of the case as loaded from that text with those overrides: the text,
/// the overrides and the bytes of every file it reads. What run records, --resume and sweep
/// merge compare. When the case does not load, case_content_hash of the text (such a point is
/// redone, never reused).
[[nodiscard]] std::string case_input_hash(std::string_view toml_text, const std::string& name,
                                          const std::vector<std::string>& overrides);

}  // namespace vbi
