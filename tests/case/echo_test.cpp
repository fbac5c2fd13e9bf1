// A user's text inside a message (vbi/echo.hpp): escaped where it is not printable UTF-8 and
// bounded, so that binary junk or a megabyte line is not written back to the terminal.
#include <gtest/gtest.h>

#include <string>

#include "vbi/case/case_error.hpp"
#include "vbi/echo.hpp"

namespace vbi {
namespace {

TEST(Echo, ControlBytesAndInvalidUtf8AreEscapedAndValidUtf8Kept) {
  using namespace std::string_literals;
  EXPECT_EQ(echo("a\0b\xFF" "c\x7F m\xC2\xB2"s), "a\\x00b\\xFFc\\x7F m\xC2\xB2");
  EXPECT_EQ(echo("tab\there, line\nbreak"), "tab\there, line\\x0Abreak");
  // A truncated sequence, an overlong encoding and a surrogate are no valid UTF-8.
  EXPECT_EQ(echo("\xE2\x82"), "\\xE2\\x82");
  EXPECT_EQ(echo("\xC0\xAF"), "\\xC0\\xAF");
  EXPECT_EQ(echo("\xED\xA0\x80"), "\\xED\\xA0\\x80");
}

// At the bound: a text of exactly max_bytes is kept whole; one byte more is cut in the middle
// and says how long it was.
TEST(Echo, TextIsKeptUpToItsBoundAndCutInTheMiddleBeyond) {
  const std::string at_bound(80, 'x');
  EXPECT_EQ(echo(at_bound, 80), at_bound);
  const std::string beyond = std::string(40, 'a') + std::string(41, 'b');
  const std::string e = echo(beyond, 80);
  EXPECT_LE(e.size(), 80U);
  EXPECT_EQ(e.front(), 'a');
  EXPECT_EQ(e.back(), 'b');
  EXPECT_NE(e.find("[81 bytes in all]"), std::string::npos) << e;
}

TEST(Echo, AMegabyteOfBinaryJunkBecomesABoundedLine) {
  std::string junk(1 << 20, '\0');
  for (std::size_t i = 0; i < junk.size(); ++i) junk[i] = static_cast<char>((i * 2654435761u) >> 13);
  const std::string e = echo(junk, 120);
  EXPECT_LE(e.size(), 120U);
  for (const char c : e) EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20 && c != '\t') << e;
  EXPECT_NE(e.find("[1048576 bytes in all]"), std::string::npos) << e;
}

// CaseError's message is bounded line by line: the location and key stay readable.
TEST(Echo, ACaseErrorQuotingAHugeValueStaysShort) {
  const CaseError e(SourceLocation{"case.toml", 3, 1}, "title", " = \"" + std::string(1'000'000, 'y') + "\": too long");
  const std::string what = e.what();
  EXPECT_LE(what.size(), 400U);
  EXPECT_EQ(what.rfind("case.toml:3:1: title = \"yyy", 0), 0U) << what;
  EXPECT_NE(what.find("\": too long"), std::string::npos) << what;
}

}  // namespace
}  // namespace vbi
