// A fresh directory per call, so that tests running in parallel processes
// never share files.
#ifndef UAVTRACK_TESTS_TESTING_TEMP_DIR_H_
#define UAVTRACK_TESTS_TESTING_TEMP_DIR_H_

#include <stdlib.h>

#include <string>

#include "gtest/gtest.h"

namespace uavtrack::testing_util {

inline std::string MakeTempDir() {
  std::string pattern = ::testing::TempDir() + "/uavtrack_XXXXXX";
  const char* dir = mkdtemp(pattern.data());
  EXPECT_NE(dir, nullptr);
  return pattern;
}

}  // namespace uavtrack::testing_util

#endif  // UAVTRACK_TESTS_TESTING_TEMP_DIR_H_
