#include "aramis/io/text.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>

namespace {

bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

// Random strings over blanks and a few printable characters: trimmed() is the input without its blank ends, and
// the characters between the first and the last non-blank one are kept as they are.
TEST(IoText, TrimmedDropsTheBlankEndsAndKeepsTheMiddle) {
  std::mt19937 rng(11);
  const std::string alphabet = " \t\r\nab,;";
  std::uniform_int_distribution<std::size_t> pick(0, alphabet.size() - 1), length(0, 12);
  for (int k = 0; k < 5000; ++k) {
    std::string s;
    for (std::size_t n = length(rng); n > 0; --n) s += alphabet[pick(rng)];
    std::size_t first = 0;
    while (first < s.size() && isBlank(s[first])) ++first;
    std::size_t end = s.size();
    while (end > first && isBlank(s[end - 1])) --end;
    const std::string t = aramis::io::trimmed(s);
    ASSERT_EQ(t, s.substr(first, end - first)) << "case " << k << ": '" << s << "'";
    if (!t.empty()) {
      EXPECT_FALSE(isBlank(t.front()));
      EXPECT_FALSE(isBlank(t.back()));
    }
  }
}

}  // namespace
