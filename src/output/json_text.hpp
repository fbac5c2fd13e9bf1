#pragma once
// Private to the output room: the JSON text of a summary, and the "case" block that the run and
// mechanism summaries share. nlohmann stays out of the public headers.

#include <string>

#include <nlohmann/json.hpp>

#include "vbi/case_info.hpp"

namespace vbi::detail {

/// Keys come out in the order they were set.
using Json = nlohmann::ordered_json;

/// Indented by two, with a final newline. Non-finite numbers come out as null (nlohmann's
/// rule); bytes that are not UTF-8 (a file name, say) as U+FFFD instead of an exception.
inline std::string json_text(const Json& j) { return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n"; }

/// {"file", "title", "hash", "overrides"}.
inline Json case_json(const CaseInfo& info) {
  Json j;
  j["file"] = info.source_file;
  j["title"] = info.title;
  j["hash"] = info.content_hash;
  j["overrides"] = info.overrides;
  // The files the case read, whose bytes the hash covers (none: an empty list).
  j["inputs"] = Json::array();
  for (const CaseInput& in : info.inputs) j["inputs"].push_back({{"key", in.key}, {"path", in.path}, {"hash", in.content_hash}});
  return j;
}

}  // namespace vbi::detail
