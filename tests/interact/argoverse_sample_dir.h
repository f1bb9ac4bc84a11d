// A scene directory for labeling tests: the five real Argoverse files of
// tests/data/argoverse_sample (2645, 3700, 3828, 3861, 4791) plus the
// argoverse-api fixture with 2 timestamps as 0.csv (skipped by every reader
// with "wrong_step_count").
#pragma once

#include <filesystem>
#include <string>

namespace ssli::interact::testing {

inline void CopyArgoverseSample(const std::filesystem::path& scenes) {
  namespace fs = std::filesystem;
  fs::create_directories(scenes);
  const fs::path data = fs::path(SSLI_TEST_DATA_DIR) / "argoverse_sample";
  for (const char* name : {"2645", "3700", "3828", "3861", "4791"})
    fs::copy_file(data / "data" / (std::string(name) + ".csv"),
                  scenes / (std::string(name) + ".csv"));
  fs::copy_file(data / "api_fixture_0.csv", scenes / "0.csv");
}

}  // namespace ssli::interact::testing
