// Whole-file read and write for the io tests' fixtures (bytes as they are).
#ifndef SSLI_TESTS_IO_FILE_TEXT_H_
#define SSLI_TESTS_IO_FILE_TEXT_H_

#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace ssli::testing_io {

inline std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Replaces `path` with `text`; a failed write fails the test.
inline void Spit(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

}  // namespace ssli::testing_io

#endif  // SSLI_TESTS_IO_FILE_TEXT_H_
