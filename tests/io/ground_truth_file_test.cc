#include "lib/io/ground_truth_file.h"

#include <utility>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/double_bits.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::io {
namespace {

using ::testing::HasSubstr;
using testing_util::WriteTempFile;

TEST(GroundTruthFileTest, RoundTrips) {
  std::vector<TargetTruth> rows = {{100, 1, {1.5, -2.25, 10}, true},
                                   {100, 2, {30, 40, 5.125}, false},
                                   {200, 1, {1.6, -2.2, 10.01}, true}};
  const std::string path = testing_util::MakeTempDir() + "/gt.csv";
  ASSERT_TRUE(WriteGroundTruthFile(path, rows).ok());
  auto back = ReadGroundTruthFile(path);
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_EQ(back->size(), rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ((*back)[i].t_ns, rows[i].t_ns);
    EXPECT_EQ((*back)[i].target_id, rows[i].target_id);
    EXPECT_NEAR(((*back)[i].position - rows[i].position).norm(), 0, 1e-6);
    EXPECT_EQ((*back)[i].visible, rows[i].visible);
  }
}

TEST(GroundTruthFileTest, ErrorsNameFileAndLine) {
  const std::string h = "t_ns,target_id,x,y,z,visible\n";
  struct Case {
    std::string text;
    const char* message;
  };
  const Case cases[] = {
      {"t,id,x,y,z,v\n", ":1: expected the header"},
      {h + "1,1,0,0,0\n", ":2: expected 6 fields, got 5"},
      {h + "1,1,0,0,0,2\n", ":2: visible: expected 0 or 1"},
      {h + "1,1,0,zz,0,1\n", ":2: y: not a number"},
      {h + "2,1,0,0,0,1\n1,2,0,0,0,1\n", ":3: t_ns 1 is before"},
      {h + "1,1,0,0,0,1\n1,1,5,0,0,1\n", ":3: target 1 appears twice"},
      {h + "1,1,0,0,inf,1\n", ":2: position is not finite"},
  };
  for (const Case& c : cases) {
    const std::string path = WriteTempFile("ground_truth.csv", c.text);
    auto rows = ReadGroundTruthFile(path);
    EXPECT_EQ(rows.status().code(), absl::StatusCode::kInvalidArgument) << c.text;
    EXPECT_THAT(rows.status().message(), HasSubstr(path + c.message)) << c.text;
  }
}

TEST(GroundTruthFileTest, ReadsThePlainMotFormatAsAllVisible) {
  // The five-column MOT truth has no visible column: each row is a target the
  // metrics count, so each reads as visible.
  const std::string path =
      WriteTempFile("ground_truth.csv", "# from a simulation\nt_ns,target_id,x,y,z\n100,1,1.5,-2,3\n100,2,0,0,0\n200,1,1.6,-2,3\n");
  auto rows = ReadGroundTruthFile(path);
  ASSERT_TRUE(rows.ok()) << rows.status();
  ASSERT_EQ(rows->size(), 3u);
  EXPECT_EQ((*rows)[0].t_ns, 100);
  EXPECT_EQ((*rows)[0].target_id, 1);
  EXPECT_EQ((*rows)[0].position, Eigen::Vector3d(1.5, -2, 3));
  EXPECT_EQ((*rows)[1].target_id, 2);
  EXPECT_EQ((*rows)[2].t_ns, 200);
  for (const TargetTruth& row : *rows) EXPECT_TRUE(row.visible);

  // The same checks as the six-column form, with five fields a row.
  const std::string h = "t_ns,target_id,x,y,z\n";
  const std::pair<std::string, const char*> errors[] = {
      {h + "1,1,0,0,0,1\n", ":2: expected 5 fields, got 6"},
      {h + "1,1,0,zz,0\n", ":2: y: not a number"},
      {h + "2,1,0,0,0\n1,2,0,0,0\n", ":3: t_ns 1 is before"},
      {h + "1,1,0,0,0\n1,1,5,0,0\n", ":3: target 1 appears twice"},
      {h + "1,1,nan,0,0\n", ":2: position is not finite"},
      {"t_ns,target_id,x,y\n", ":1: expected the header 't_ns,target_id,x,y,z,visible' or 't_ns,target_id,x,y,z'"},
  };
  for (const auto& [text, message] : errors) {
    const std::string bad = WriteTempFile("ground_truth.csv", text);
    auto result = ReadGroundTruthFile(bad);
    EXPECT_EQ(result.status().code(), absl::StatusCode::kInvalidArgument) << text;
    EXPECT_THAT(result.status().message(), HasSubstr(bad + message)) << text;
  }
}

TEST(GroundTruthFileTest, RoundTripsEveryBit) {
  using testing_util::Bits;
  const std::vector<double> v = testing_util::AwkwardDoubles(3000, 4);
  std::vector<TargetTruth> rows;
  for (size_t i = 0; i + 3 <= v.size(); i += 3) {
    rows.push_back({static_cast<int64_t>(i), 1, {v[i], v[i + 1], v[i + 2]}, i % 2 == 0});
  }
  const std::string path = testing_util::MakeTempDir() + "/gt.csv";
  ASSERT_TRUE(WriteGroundTruthFile(path, rows).ok());
  auto back = ReadGroundTruthFile(path);
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_EQ(back->size(), rows.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    for (int k = 0; k < 3; ++k) ASSERT_EQ(Bits((*back)[r].position[k]), Bits(rows[r].position[k])) << "row " << r;
  }
}

}  // namespace
}  // namespace uavtrack::io
