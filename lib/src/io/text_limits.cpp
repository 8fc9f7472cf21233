#include "tubempc/io/text_limits.hpp"

#include "tubempc/common/errors.hpp"

namespace tubempc {

void check_nesting_depth(const std::string& text, const std::string& what, int max_depth) {
  int depth = 0;
  char quote = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (quote) {
      if (quote == '"' && ch == '\\') ++i;
      else if (ch == quote) quote = 0;
      continue;
    }
    if (ch == '"' || (ch == '\'' && (i == 0 || text[i - 1] == ' ' || text[i - 1] == '[' || text[i - 1] == '{' ||
                                     text[i - 1] == ',' || text[i - 1] == ':' || text[i - 1] == '\n'))) {
      quote = ch;
    } else if (ch == '#' && (i == 0 || text[i - 1] == ' ' || text[i - 1] == '\n')) {
      while (i < text.size() && text[i] != '\n') ++i;  // a YAML comment (JSON has none)
    } else if (ch == '[' || ch == '{') {
      if (++depth > max_depth) {
        throw ScenarioError(what + ": nested deeper than " + std::to_string(max_depth) + " levels (at byte " + std::to_string(i) + ")");
      }
    } else if ((ch == ']' || ch == '}') && depth > 0) {
      --depth;
    }
  }
}

std::string bounded_message(const std::string& message, std::size_t max_chars) {
  if (message.size() <= max_chars) return message;
  return message.substr(0, max_chars) + "... (" + std::to_string(message.size() - max_chars) + " more characters)";
}

}  // namespace tubempc
