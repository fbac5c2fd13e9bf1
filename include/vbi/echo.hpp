#pragma once
// A user's text inside a message, echoed bounded and escaped: a case file or CSV of binary
// junk, or a line of a megabyte, must not be written back to the terminal as it is.

#include <cstddef>
#include <string>
#include <string_view>

namespace vbi {

/// `text` for a message: every byte that is not printable UTF-8 (a control character, NUL,
/// DEL, a byte of no valid sequence) as \xNN; a result longer than `max_bytes` keeps its start
/// and end around "…[N bytes]…". Tabs stay; newlines are escaped.
[[nodiscard]] std::string echo(std::string_view text, std::size_t max_bytes = 80);

/// A whole message: each line as `echo` gives it, bounded at `max_line_bytes`; the newlines
/// between lines are kept.
[[nodiscard]] std::string bounded_message(std::string_view message, std::size_t max_line_bytes = 400);

}  // namespace vbi
