#include "io/echo_text.h"

namespace ssli::io {

std::string EscapedExcerpt(std::string_view text, size_t max_bytes) {
  const std::string_view shown = text.substr(0, max_bytes);
  std::string quoted;
  quoted.reserve(shown.size() + 32);
  for (const char c : shown) {
    const unsigned char byte = static_cast<unsigned char>(c);
    if (c == '\'' || c == '\\') {
      quoted.push_back('\\');
      quoted.push_back(c);
    } else if (byte < 0x20 || byte >= 0x7f) {
      constexpr char kHex[] = "0123456789abcdef";
      quoted += "\\x";
      quoted.push_back(kHex[byte >> 4]);
      quoted.push_back(kHex[byte & 0xf]);
    } else {
      quoted.push_back(c);
    }
  }
  if (shown.size() < text.size()) {
    quoted += "... (" + std::to_string(text.size()) + " bytes)";
  }
  return quoted;
}

std::string QuotedExcerpt(std::string_view text, size_t max_bytes) {
  const std::string_view shown = text.substr(0, max_bytes);
  std::string quoted = "'" + EscapedExcerpt(shown, max_bytes) + "'";
  if (shown.size() < text.size()) {
    quoted += "... (" + std::to_string(text.size()) + " bytes)";
  }
  return quoted;
}

}  // namespace ssli::io
