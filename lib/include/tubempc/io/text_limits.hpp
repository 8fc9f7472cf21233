// Limits every reader applies before it parses: the nesting depth of brackets and braces
// outside quoted strings (a recursive parser would overflow its stack on "[[[[...", and its
// error would quote the whole text), so that deep input is one short ScenarioError.
#pragma once

#include <string>

namespace tubempc {

inline constexpr int kMaxNestingDepth = 64;

// Throws ScenarioError("WHAT: nested deeper than MAX levels (at byte B)") when '[' / '{' nest
// deeper than max_depth outside "..." and '...' strings (with backslash escapes in "...").
void check_nesting_depth(const std::string& text, const std::string& what, int max_depth = kMaxNestingDepth);

// A message cut to at most `max_chars` characters (an error line quotes no whole input).
std::string bounded_message(const std::string& message, std::size_t max_chars = 400);

}  // namespace tubempc
