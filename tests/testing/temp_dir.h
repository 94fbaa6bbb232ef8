// A fresh directory per call, so that tests running in parallel processes
// never share files.
#ifndef UAVTRACK_TESTS_TESTING_TEMP_DIR_H_
#define UAVTRACK_TESTS_TESTING_TEMP_DIR_H_

#include <stdlib.h>

#include <fstream>
#include <string>

#include "gtest/gtest.h"

namespace uavtrack::testing_util {

inline std::string MakeTempDir() {
  std::string pattern = ::testing::TempDir() + "/uavtrack_XXXXXX";
  const char* dir = mkdtemp(pattern.data());
  EXPECT_NE(dir, nullptr);
  return pattern;
}

// Writes text to a file of that name in a fresh directory; returns its path.
inline std::string WriteTempFile(const std::string& name, const std::string& text) {
  const std::string path = MakeTempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace uavtrack::testing_util

#endif  // UAVTRACK_TESTS_TESTING_TEMP_DIR_H_
