#include "lib/eval/detection_metrics.h"

#include "gtest/gtest.h"

namespace uavtrack::eval {
namespace {

Detection At(double x, double y, double z) {
  Detection d;
  d.position_global = {x, y, z};
  return d;
}

TEST(DetectionEvaluatorTest, HandWorkedFrames) {
  DetectionEvaluator e;
  // Frame 1: one visible target, detected 0.5 m off, plus a false positive.
  const std::vector<TargetTruth> f1 = {{1, 1, {10, 0, 0}, true}};
  e.AddFrame(f1, std::vector<Detection>{At(10.5, 0, 0), At(30, 0, 0)});
  // Frame 2: two visible targets 1 m apart; detections swapped in order.
  const std::vector<TargetTruth> f2 = {{2, 1, {0, 0, 0}, true}, {2, 2, {1, 0, 0}, true}};
  const std::vector<int64_t> matched = e.AddFrame(f2, std::vector<Detection>{At(1.1, 0, 0), At(-0.1, 0, 0)});
  EXPECT_EQ(matched, (std::vector<int64_t>{2, 1}));
  // Frame 3: visible target missed; an invisible target's neighbour is FP.
  const std::vector<TargetTruth> f3 = {{3, 1, {5, 5, 5}, true}, {3, 2, {-5, 0, 0}, false}};
  EXPECT_EQ(e.AddFrame(f3, std::vector<Detection>{At(-5, 0, 0)}), std::vector<int64_t>{kNoTarget});
  // Frame 4: nothing visible, nothing detected.
  const std::vector<TargetTruth> f4 = {{4, 1, {5, 5, 5}, false}};
  e.AddFrame(f4, {});

  const DetectionMetrics& m = e.metrics();
  EXPECT_EQ(m.frames, 4);
  EXPECT_EQ(m.visible_frames, 3);
  EXPECT_EQ(m.detected_frames, 2);
  EXPECT_EQ(m.visible_targets, 4);
  EXPECT_EQ(m.tp, 3);
  EXPECT_EQ(m.fp, 2);
  EXPECT_EQ(m.fn, 1);
  EXPECT_DOUBLE_EQ(m.precision(), 3.0 / 5.0);
  EXPECT_DOUBLE_EQ(m.recall(), 3.0 / 4.0);
  EXPECT_DOUBLE_EQ(m.f1(), 6.0 / 9.0);
  EXPECT_DOUBLE_EQ(m.detection_rate(), 2.0 / 3.0);
  // Errors 0.5, 0.1, 0.1 (the optimal matching un-swaps frame 2).
  EXPECT_NEAR(m.rmse(), std::sqrt((0.25 + 0.01 + 0.01) / 3.0), 1e-12);
}

TEST(DetectionEvaluatorTest, MatchDistanceIsInclusiveAndConfigurable) {
  DetectionEvaluator e;
  const std::vector<TargetTruth> t = {{1, 1, {0, 0, 0}, true}};
  e.AddFrame(t, std::vector<Detection>{At(2.0, 0, 0)});
  EXPECT_EQ(e.metrics().tp, 1);
  DetectionMatchOptions tight;
  tight.max_distance = 1.0;
  DetectionEvaluator f(tight);
  f.AddFrame(t, std::vector<Detection>{At(1.5, 0, 0)});
  EXPECT_EQ(f.metrics().tp, 0);
  EXPECT_EQ(f.metrics().fp, 1);
  EXPECT_EQ(f.metrics().fn, 1);
}

TEST(DetectionEvaluatorTest, OneDetectionCannotMatchTwoTargets) {
  DetectionEvaluator e;
  const std::vector<TargetTruth> t = {{1, 1, {0, 0, 0}, true}, {1, 2, {0.5, 0, 0}, true}};
  e.AddFrame(t, std::vector<Detection>{At(0.25, 0, 0)});
  EXPECT_EQ(e.metrics().tp, 1);
  EXPECT_EQ(e.metrics().fn, 1);
}

TEST(DetectionEvaluatorTest, PaperMrCountsGiveItsTrueRates) {
  // The paper prints P 0.891 / R 0.804 for TP 318, FP 36, FN 310; the counts
  // say 0.898 / 0.506, and the metrics follow the counts.
  DetectionMetrics m;
  m.tp = 318;
  m.fp = 36;
  m.fn = 310;
  EXPECT_NEAR(m.precision(), 0.898, 5e-4);
  EXPECT_NEAR(m.recall(), 0.506, 5e-4);
}

TEST(DetectionEvaluatorTest, EmptyMetricsHaveZeroRates) {
  const DetectionMetrics m;
  EXPECT_EQ(m.precision(), 0.0);
  EXPECT_EQ(m.recall(), 0.0);
  EXPECT_EQ(m.rmse(), 0.0);
}

TEST(CountReturnsNearTest, CountsPointsAroundTheTargetInTheSensorFrame) {
  Scan s;
  s.points = {{10, 0, 0, 0}, {10.3f, 0.2f, 0, 0}, {10, 0.6f, 0, 0}, {0, 0, 0, 0}};
  Pose pose;
  pose.position = {100, 0, 0};
  pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  // Sensor (10, 0, 0) is global (90, 0, 0).
  EXPECT_EQ(CountReturnsNear(s, pose, {90, 0, 0}, 0.5), 2);
  DetectionEvaluator e;
  e.AddTargetReturns(s, pose, std::vector<TargetTruth>{{0, 1, {90, 0, 0}, true}, {0, 2, {0, 0, 0}, false}});
  EXPECT_EQ(e.metrics().returns_histogram.at(2), 1);
  EXPECT_EQ(e.metrics().returns_histogram.size(), 1u);
}

}  // namespace
}  // namespace uavtrack::eval
