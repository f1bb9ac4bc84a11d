// A fresh, empty temporary directory per test (ctest runs tests in
// parallel), under ::testing::TempDir(), named after the test and the
// process; removed when the test program exits.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace ssli::solver::test {

inline std::string TestDir() {
  struct Created {
    std::vector<std::filesystem::path> dirs;
    ~Created() {
      std::error_code ignored;
      for (const auto& d : dirs) std::filesystem::remove_all(d, ignored);
    }
  };
  static Created created;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) /
                                    ("ssli_solver_" + std::string(info->test_suite_name()) + "_" +
                                     info->name() + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  created.dirs.push_back(dir);
  return dir.string();
}

}  // namespace ssli::solver::test
