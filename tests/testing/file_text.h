// A file's text for a test's expectations: a failed read is a test failure
// naming the file, and gives "".
#ifndef UAVTRACK_TESTS_TESTING_FILE_TEXT_H_
#define UAVTRACK_TESTS_TESTING_FILE_TEXT_H_

#include <string>

#include "gtest/gtest.h"
#include "lib/io/text_file.h"

namespace uavtrack::testing_util {

inline std::string FileText(const std::string& path) {
  absl::StatusOr<std::string> text = io::ReadTextFile(path);
  EXPECT_TRUE(text.ok()) << path << ": " << text.status();
  return text.ok() ? *text : "";
}

}  // namespace uavtrack::testing_util

#endif  // UAVTRACK_TESTS_TESTING_FILE_TEXT_H_
