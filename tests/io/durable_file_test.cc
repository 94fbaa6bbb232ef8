#include "lib/io/durable_file.h"

#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/file_text.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::io {
namespace {

using testing_util::FileText;
using testing_util::IsOk;
using testing_util::MakeTempDir;

// The names in `dir`, for what a write leaves behind.
std::vector<std::string> Names(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(DurableFileTest, CreatesAndReplacesWholeFilesLeavingNoTemporary) {
  const std::string dir = MakeTempDir();
  const std::string path = dir + "/map.svg";
  ASSERT_THAT(ReplaceFileDurably(path, "a long first version\n"), IsOk());
  EXPECT_EQ(FileText(path), "a long first version\n");
  ASSERT_THAT(ReplaceFileDurably(path, "short\n"), IsOk());
  EXPECT_EQ(FileText(path), "short\n");  // nothing of the longer one left
  ASSERT_THAT(ReplaceFileDurably(path, ""), IsOk());
  EXPECT_EQ(FileText(path), "");
  EXPECT_EQ(Names(dir), std::vector<std::string>{"map.svg"});
  // Readable by others as any file the user creates (the umask decides).
  struct stat st;
  ASSERT_EQ(stat(path.c_str(), &st), 0);
  EXPECT_NE(st.st_mode & S_IRUSR, 0u);
}

TEST(DurableFileTest, ErrorsNameTheFileAndLeaveNoTemporary) {
  const std::string dir = MakeTempDir();
  const absl::Status missing = ReplaceFileDurably(dir + "/no/such/dir/map.svg", "x");
  EXPECT_FALSE(missing.ok());
  EXPECT_THAT(std::string(missing.message()), ::testing::HasSubstr(dir + "/no/such/dir/map.svg.tmp: cannot create"));
  // A directory in the way: the rename fails, the old directory stays, the
  // temporary file goes.
  std::filesystem::create_directory(dir + "/taken");
  const absl::Status taken = ReplaceFileDurably(dir + "/taken", "x");
  EXPECT_FALSE(taken.ok());
  EXPECT_THAT(std::string(taken.message()), ::testing::HasSubstr(dir + "/taken: cannot replace with"));
  EXPECT_EQ(Names(dir), std::vector<std::string>{"taken"});
  EXPECT_TRUE(std::filesystem::is_directory(dir + "/taken"));
}

}  // namespace
}  // namespace uavtrack::io
