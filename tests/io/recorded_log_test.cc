#include "lib/io/recorded_log.h"

#include <filesystem>
#include <fstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/io/text_file.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::io {
namespace {

using ::testing::HasSubstr;
constexpr int64_t kT0 = 1700000000000000000;
constexpr int64_t kDt = 100'000'000;

struct Frame {
  Scan scan;
  Pose pose;
  std::vector<TargetTruth> truth;
};

std::vector<Frame> Frames(int n) {
  std::vector<Frame> frames(n);
  for (int k = 0; k < n; ++k) {
    Frame& f = frames[k];
    f.scan.t_ns = kT0 + k * kDt;
    for (int i = 0; i < 50 + k; ++i) {
      f.scan.points.push_back({0.1f * i, 1.0f * k, -2.0f, 7.0f});
      f.scan.time_offset_ns.push_back(static_cast<uint32_t>(i * 2000));
    }
    f.pose.position = {0.5 * k, 0, 14};
    f.pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.01 * k, Eigen::Vector3d::UnitZ()));
    f.truth = {{f.scan.t_ns, 7, {10.0 + k, 5, 12}, k % 3 != 0}, {f.scan.t_ns, 9, {-3, 2, 8}, true}};
  }
  return frames;
}

std::string WriteLog(const std::vector<Frame>& frames) {
  const std::string dir = testing_util::MakeTempDir() + "/log";
  auto writer = RecordedLogWriter::Create(dir, {});
  EXPECT_TRUE(writer.ok()) << writer.status();
  for (const Frame& f : frames) EXPECT_TRUE(writer->Add(f.scan, f.pose, f.truth).ok());
  EXPECT_TRUE(writer->Finish().ok());
  return dir;
}

TEST(RecordedLogTest, RoundTripsScansPosesAndTruth) {
  const std::vector<Frame> frames = Frames(5);
  auto log = RecordedLog::Open(WriteLog(frames));
  ASSERT_TRUE(log.ok()) << log.status();
  ASSERT_EQ(log->size(), 5u);
  EXPECT_TRUE(log->has_ground_truth());
  for (size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(log->entry(k).index, static_cast<int64_t>(k));
    EXPECT_EQ(log->entry(k).file, absl::StrFormat("scans/%06d.pcd", k));
    auto scan = log->ReadScan(k);
    ASSERT_TRUE(scan.ok()) << scan.status();
    EXPECT_EQ(scan->t_ns, frames[k].scan.t_ns);
    ASSERT_EQ(scan->points.size(), frames[k].scan.points.size());
    for (size_t i = 0; i < scan->points.size(); ++i) {
      EXPECT_EQ(scan->points[i].x, frames[k].scan.points[i].x);
      EXPECT_EQ(scan->points[i].y, frames[k].scan.points[i].y);
      EXPECT_EQ(scan->points[i].z, frames[k].scan.points[i].z);
      EXPECT_EQ(scan->points[i].intensity, frames[k].scan.points[i].intensity);
    }
    EXPECT_EQ(scan->time_offset_ns, frames[k].scan.time_offset_ns);
    EXPECT_NEAR((log->PoseAt(k).position - frames[k].pose.position).norm(), 0, 1e-9);
    EXPECT_NEAR(log->PoseAt(k).orientation.angularDistance(frames[k].pose.orientation), 0, 1e-8);
    const auto truth = log->TruthAt(k);
    ASSERT_EQ(truth.size(), 2u);
    EXPECT_EQ(truth[0].target_id, 7);
    EXPECT_EQ(truth[0].visible, frames[k].truth[0].visible);
    EXPECT_NEAR((truth[0].position - frames[k].truth[0].position).norm(), 0, 1e-6);
  }
}

TEST(RecordedLogTest, PosesAreInterpolatedAtScanTimes) {
  const std::string dir = WriteLog(Frames(3));
  // Replace the poses by two that bracket the scans, 0.2 s apart.
  ASSERT_TRUE(WriteTextFileAtomically(dir + "/" + kPosesFile,
                                      absl::StrCat(FormatNsAsSeconds(kT0), " 0 0 0 0 0 0 1\n",
                                                   FormatNsAsSeconds(kT0 + 2 * kDt), " 2 0 0 0 0 0 1\n"))
                  .ok());
  auto log = RecordedLog::Open(dir);
  ASSERT_TRUE(log.ok()) << log.status();
  EXPECT_NEAR(log->PoseAt(1).position.x(), 1.0, 1e-12);
}

TEST(RecordedLogTest, WorksWithoutGroundTruth) {
  const std::string dir = WriteLog(Frames(2));
  std::filesystem::remove(dir + "/" + kGroundTruthFile);
  auto log = RecordedLog::Open(dir);
  ASSERT_TRUE(log.ok());
  EXPECT_FALSE(log->has_ground_truth());
  EXPECT_TRUE(log->TruthAt(0).empty());
}

TEST(RecordedLogTest, ALogCutShortIsStillReadable) {
  const std::string dir = testing_util::MakeTempDir() + "/partial";
  {
    auto writer = RecordedLogWriter::Create(dir, {});
    ASSERT_TRUE(writer.ok());
    for (const Frame& f : Frames(3)) ASSERT_TRUE(writer->Add(f.scan, f.pose, f.truth).ok());
    // No Finish(): the process "dies" here.
    auto log = RecordedLog::Open(dir);
    ASSERT_TRUE(log.ok()) << log.status();
    EXPECT_EQ(log->size(), 3u);
  }
}

void Rewrite(const std::string& path, const std::string& from, const std::string& to) {
  std::string text = *ReadTextFile(path);
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  ASSERT_TRUE(WriteTextFileAtomically(path, text).ok());
}

TEST(RecordedLogTest, BrokenLogsFailAtOpenNamingFileAndLine) {
  {
    const std::string dir = WriteLog(Frames(3));
    std::filesystem::remove(dir + "/scans/000001.pcd");
    auto log = RecordedLog::Open(dir);
    EXPECT_THAT(log.status().message(), HasSubstr("scans.csv:3: scans/000001.pcd: no such file"));
  }
  {
    const std::string dir = WriteLog(Frames(3));
    Rewrite(dir + "/scans.csv", absl::StrCat(kT0 + 2 * kDt), absl::StrCat(kT0 + kDt));
    auto log = RecordedLog::Open(dir);
    EXPECT_THAT(log.status().message(), HasSubstr("scans.csv:4: t_ns"));
    EXPECT_THAT(log.status().message(), HasSubstr("is not after the previous scan's"));
  }
  {
    const std::string dir = WriteLog(Frames(3));
    Rewrite(dir + "/scans.csv", absl::StrCat(",", kT0 + kDt, ","), ",12x,");
    EXPECT_THAT(RecordedLog::Open(dir).status().message(), HasSubstr("scans.csv:3: t_ns: not an integer: '12x'"));
  }
  {
    const std::string dir = WriteLog(Frames(3));
    std::filesystem::remove(dir + "/" + kPosesFile);
    EXPECT_EQ(RecordedLog::Open(dir).status().code(), absl::StatusCode::kNotFound);
  }
  {
    // Poses that stop long before the last scan.
    const std::string dir = WriteLog(Frames(12));
    ASSERT_TRUE(WriteTextFileAtomically(dir + "/" + kPosesFile,
                                        absl::StrCat(FormatNsAsSeconds(kT0), " 0 0 0 0 0 0 1\n"))
                    .ok());
    auto log = RecordedLog::Open(dir);
    EXPECT_THAT(log.status().message(), HasSubstr("scans.csv:8: scan 6: no ego pose near"));
    EXPECT_THAT(log.status().message(), HasSubstr("ego_poses.txt"));
  }
  {
    const std::string dir = WriteLog(Frames(3));
    // Both rows of the second scan move 5 ns away from its time.
    Rewrite(dir + "/" + kGroundTruthFile, absl::StrCat(kT0 + kDt, ",7"), absl::StrCat(kT0 + kDt + 5, ",7"));
    Rewrite(dir + "/" + kGroundTruthFile, absl::StrCat(kT0 + kDt, ",9"), absl::StrCat(kT0 + kDt + 5, ",9"));
    EXPECT_THAT(RecordedLog::Open(dir),
                testing_util::StatusIs(absl::StatusCode::kInvalidArgument,
                                       "ground_truth.csv:4: t_ns 1700000000100000005 is not the time of any scan"));
  }
  EXPECT_EQ(RecordedLog::Open("/nonexistent/log").status().code(), absl::StatusCode::kNotFound);
}

TEST(RecordedLogWriterTest, RefusesToOverwriteUnlessAsked) {
  const std::string dir = WriteLog(Frames(4));
  EXPECT_EQ(RecordedLogWriter::Create(dir, {}).status().code(), absl::StatusCode::kAlreadyExists);
  RecordedLogWriter::Options overwrite;
  overwrite.overwrite = true;
  auto writer = RecordedLogWriter::Create(dir, overwrite);
  ASSERT_TRUE(writer.ok());
  const std::vector<Frame> two = Frames(2);
  for (const Frame& f : two) ASSERT_TRUE(writer->Add(f.scan, f.pose, f.truth).ok());
  ASSERT_TRUE(writer->Finish().ok());
  EXPECT_EQ(RecordedLog::Open(dir)->size(), 2u);
  EXPECT_FALSE(std::filesystem::exists(dir + "/scans/000003.pcd"));  // old scans gone
}

TEST(RecordedLogWriterTest, RejectsBadScans) {
  auto writer = RecordedLogWriter::Create(testing_util::MakeTempDir() + "/w", {});
  ASSERT_TRUE(writer.ok());
  std::vector<Frame> f = Frames(2);
  ASSERT_TRUE(writer->Add(f[1].scan, f[1].pose, f[1].truth).ok());
  EXPECT_THAT(writer->Add(f[0].scan, f[0].pose, f[0].truth).message(), HasSubstr("is not after"));
  f[1].scan.t_ns += kDt;
  Pose bad = f[1].pose;
  bad.orientation.coeffs() *= 2.0;
  EXPECT_THAT(writer->Add(f[1].scan, bad, {}).message(), HasSubstr("not unit"));
  EXPECT_THAT(writer->Add(f[1].scan, f[1].pose, f[0].truth).message(), HasSubstr("truth row t_ns"));
  std::vector<TargetTruth> twice = f[1].truth;
  for (TargetTruth& t : twice) t.t_ns = f[1].scan.t_ns;
  twice.push_back(twice[0]);
  EXPECT_THAT(writer->Add(f[1].scan, f[1].pose, twice).message(), HasSubstr("target 7 appears twice"));
  std::vector<TargetTruth> nan = {twice[0]};
  nan[0].position.x() = std::nan("");
  EXPECT_THAT(writer->Add(f[1].scan, f[1].pose, nan).message(), HasSubstr("position is not finite"));
}

}  // namespace
}  // namespace uavtrack::io
