#include "vbi/echo.hpp"

#include <fmt/format.h>

namespace vbi {
namespace {

// Length of the valid UTF-8 sequence at s[i] (RFC 3629: no overlongs, no surrogates, at most
// U+10FFFF), 0 when there is none.
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  const auto cont = [&](std::size_t k, unsigned char lo = 0x80, unsigned char hi = 0xBF) {
    return k < s.size() && b(k) >= lo && b(k) <= hi;
  };
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) return cont(i + 1) ? 2 : 0;
  if (c >= 0xE0 && c <= 0xEF) {
    const unsigned char lo = c == 0xE0 ? 0xA0 : 0x80, hi = c == 0xED ? 0x9F : 0xBF;
    return cont(i + 1, lo, hi) && cont(i + 2) ? 3 : 0;
  }
  if (c >= 0xF0 && c <= 0xF4) {
    const unsigned char lo = c == 0xF0 ? 0x90 : 0x80, hi = c == 0xF4 ? 0x8F : 0xBF;
    return cont(i + 1, lo, hi) && cont(i + 2) && cont(i + 3) ? 4 : 0;
  }
  return 0;
}

// Back from `at` to the start of a character of `s` (s holds only escapes and valid UTF-8).
std::size_t character_start(std::string_view s, std::size_t at) {
  while (at > 0 && at < s.size() && (static_cast<unsigned char>(s[at]) & 0xC0) == 0x80) --at;
  return at;
}

void escape_into(std::string_view s, std::string& to) {
  for (std::size_t k = 0; k < s.size();) {
    const auto c = static_cast<unsigned char>(s[k]);
    const std::size_t n = utf8_length(s, k);
    if (n == 0 || (c < 0x20 && c != '\t') || c == 0x7F) {
      to += fmt::format("\\x{:02X}", c);
      ++k;
    } else {
      to.append(s.substr(k, n));
      k += n;
    }
  }
}

}  // namespace

std::string echo(std::string_view text, std::size_t max_bytes) {
  // A huge input is escaped only near its ends (an escape is 4 bytes a byte at most: what is
  // kept of the result comes from there).
  const std::size_t near = 4 * max_bytes + 16;
  std::string out;
  if (text.size() <= 2 * near) {
    escape_into(text, out);
  } else {
    escape_into(text.substr(0, near), out);
    escape_into(text.substr(text.size() - near), out);
  }
  if (out.size() <= max_bytes && text.size() <= 2 * near) return out;
  const std::string cut = fmt::format("…[{} bytes in all]…", text.size());
  const std::size_t keep = max_bytes > cut.size() + 8 ? max_bytes - cut.size() : 8;
  const std::size_t head = character_start(out, keep * 2 / 3);
  const std::size_t tail_from = character_start(out, out.size() - (keep - keep * 2 / 3));
  return out.substr(0, head) + cut + out.substr(tail_from);
}

std::string bounded_message(std::string_view message, std::size_t max_line_bytes) {
  std::string out;
  std::size_t start = 0;
  while (start <= message.size()) {
    const std::size_t end = message.find('\n', start);
    const std::string_view line = message.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start);
    out += echo(line, max_line_bytes);
    if (end == std::string_view::npos) break;
    out += '\n';
    start = end + 1;
  }
  return out;
}

}  // namespace vbi
