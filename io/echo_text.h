// Input text quoted in an error message. Input files are untrusted: a 20 MB
// header line must not become a 20 MB message, and ESC or other control
// bytes must not reach the terminal. So every message that echoes file
// content passes it through QuotedExcerpt: at most kMaxEchoBytes bytes,
// control and non-ASCII bytes written as \xNN, the original length stated
// when cut.
//
//   *error = path + ": unknown OBJECT_TYPE " + ssli::io::QuotedExcerpt(field);
//   // -> "unknown OBJECT_TYPE 'CAR\x1b[2J'"  or  "'AAAA...' (20000000 bytes)"
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace ssli::io {

inline constexpr size_t kMaxEchoBytes = 80;

// 'text' in single quotes, escaped and cut as above; a quote or backslash
// inside is escaped too, so the quoted form is unambiguous.
std::string QuotedExcerpt(std::string_view text, size_t max_bytes = kMaxEchoBytes);

// The same without the quotes (for text already delimited, e.g. <name>).
std::string EscapedExcerpt(std::string_view text, size_t max_bytes = kMaxEchoBytes);

}  // namespace ssli::io
