#include "lib/detect/detector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/test_constants.h"

namespace uavtrack::detect {
namespace {

using ::testing::HasSubstr;

using testing_util::kScanNs;

// A scan with a two-point target at `target` (sensor frame), a wall of 400
// points 12 m away, and ground 15 m below.
Scan MakeScan(int64_t t_ns, const Eigen::Vector3f& target) {
  Scan s;
  s.t_ns = t_ns;
  s.sensor_id = "mid360";
  s.points.push_back({target.x(), target.y(), target.z(), 10});
  s.points.push_back({target.x() + 0.2f, target.y() + 0.1f, target.z(), 10});
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) s.points.push_back({-12.0f, -2.0f + 0.1f * i, 0.1f * j, 50});
  for (int i = 0; i < 200; ++i) s.points.push_back({0.3f * (i % 20), 0.3f * (i / 20), -15.0f, 5});
  return s;
}

Pose At(double x, double y, double z) {
  Pose p;
  p.position = Eigen::Vector3d(x, y, z);
  return p;
}

Detector MakeDetector(const std::string& preset, void (*tweak)(v1::DetectorConfig*) = nullptr) {
  v1::DetectorConfig c;
  c.set_preset(preset);
  if (tweak) tweak(&c);
  auto d = Detector::Create(c);
  EXPECT_TRUE(d.ok()) << d.status();
  return std::move(d).value();
}

TEST(DetectorTest, FindsASparseTargetAndPlacesItInTheGlobalFrame) {
  Detector d = MakeDetector("O");
  const Eigen::Vector3f target(15, 3, 2);
  auto out = d.Process(MakeScan(kScanNs, target), At(100, 200, 30));
  ASSERT_TRUE(out.ok()) << out.status();
  ASSERT_EQ(out->detections.size(), 1u);
  const Detection& det = out->detections[0];
  EXPECT_EQ(det.t_ns, kScanNs);
  EXPECT_EQ(det.sensor_id, "mid360");
  EXPECT_EQ(det.point_count, 2);
  EXPECT_NEAR((det.position_sensor - Eigen::Vector3d(15.1, 3.05, 2)).norm(), 0, 0.03);
  EXPECT_NEAR((det.position_global - Eigen::Vector3d(115.1, 203.05, 32)).norm(), 0, 0.03);
  EXPECT_NEAR(det.range, det.position_sensor.norm(), 1e-12);

  const DetectorStats& s = out->stats;
  EXPECT_EQ(s.input_points, 602);
  EXPECT_EQ(s.roi.below_floor, 200);  // the ground
  EXPECT_EQ(s.roi.kept, 402);
  EXPECT_EQ(s.rejected_geometry, 1);  // the wall: 400 points, 1.9 m wide
  EXPECT_EQ(s.detections, 1);
}

TEST(DetectorTest, RotatedPoseTransformsDetections) {
  Detector d = MakeDetector("O");
  Pose pose = At(1, 2, 3);
  pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  auto out = d.Process(MakeScan(kScanNs, {15, 0, 2}), pose);
  ASSERT_TRUE(out.ok());
  ASSERT_EQ(out->detections.size(), 1u);
  // 90 degrees about z: sensor (15.1, 0.05, 2) -> global (1 - 0.05, 2 + 15.1, 5).
  EXPECT_NEAR((out->detections[0].position_global - Eigen::Vector3d(0.95, 17.1, 5)).norm(), 0, 0.03);
}

TEST(DetectorTest, JumpLayerJudgesMotionInTheGlobalFrame) {
  // The observer flies at 30 m/s past a hovering target: in the sensor frame
  // the target jumps 3 m per scan (over the 1.5 m bound), in G it stays put.
  Detector moving = MakeDetector("O");
  for (int k = 0; k < 5; ++k) {
    const float x = 15.0f - 3.0f * k;
    auto out = moving.Process(MakeScan((k + 1) * kScanNs, {x, 3, 2}), At(3.0 * k, 0, 30));
    ASSERT_TRUE(out.ok());
    EXPECT_EQ(out->detections.size(), 1u) << "scan " << k;
    EXPECT_EQ(out->stats.rejected_jump, 0) << "scan " << k;
  }
  // The same returns with a fixed pose are a real 3 m jump and are rejected
  // (the first scan has no reference and passes).
  Detector fixed = MakeDetector("O");
  for (int k = 0; k < 5; ++k) {
    const float x = 15.0f - 3.0f * k;
    auto out = fixed.Process(MakeScan((k + 1) * kScanNs, {x, 3, 2}), At(0, 0, 30));
    ASSERT_TRUE(out.ok());
    EXPECT_EQ(out->stats.rejected_jump, k == 0 ? 0 : 1) << "scan " << k;
  }
}

TEST(DetectorTest, ConsistencyLayerNeedsMOfTheLastKScans) {
  // MR: Layer 3 on, m = 2 of k = 5. The target is accepted from the third
  // scan on, once two earlier scans hold it.
  Detector d = MakeDetector("MR");
  for (int k = 0; k < 4; ++k) {
    auto out = d.Process(MakeScan((k + 1) * kScanNs, {15, 3, 2}), At(0, 0, 30));
    ASSERT_TRUE(out.ok());
    EXPECT_EQ(out->detections.size(), k >= 2 ? 1u : 0u) << "scan " << k;
    EXPECT_EQ(out->stats.rejected_consistency, k >= 2 ? 0 : 1) << "scan " << k;
  }
}

TEST(DetectorTest, IsolatedReturnsDoNotSurviveTheConsistencyLayer) {
  v1::DetectorConfig c;
  c.set_preset("S1");  // min_pts 1: every isolated return is a cluster
  auto d = Detector::Create(c);
  ASSERT_TRUE(d.ok());
  int detections = 0;
  for (int k = 0; k < 20; ++k) {
    Scan s;
    s.t_ns = (k + 1) * kScanNs;
    // One return at a new place every scan, 5 m from the last.
    s.points.push_back({10.0f + 5.0f * (k % 4), 5.0f * (k / 4), 1.0f, 1});
    auto out = d->Process(s, At(0, 0, 30));
    ASSERT_TRUE(out.ok());
    detections += static_cast<int>(out->detections.size());
  }
  EXPECT_EQ(detections, 0);
}

TEST(DetectorTest, EmptyAndAllNonFiniteScansAreValidAndCounted) {
  Detector d = MakeDetector("MR");
  Scan empty;
  empty.t_ns = kScanNs;
  auto a = d.Process(empty, At(0, 0, 0));
  ASSERT_TRUE(a.ok());
  EXPECT_TRUE(a->detections.empty());
  EXPECT_EQ(a->stats.input_points, 0);

  Scan nan_scan;
  nan_scan.t_ns = 2 * kScanNs;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  nan_scan.points.assign(1000, {nan, 0, inf, 0});
  auto b = d.Process(nan_scan, At(0, 0, 0));
  ASSERT_TRUE(b.ok());
  EXPECT_TRUE(b->detections.empty());
  EXPECT_EQ(b->stats.roi.non_finite, 1000);
  EXPECT_EQ(b->stats.voxels, 0);
}

TEST(DetectorTest, RejectsScansThatDoNotMoveForwardInTime) {
  Detector d = MakeDetector("O");
  ASSERT_TRUE(d.Process(MakeScan(2 * kScanNs, {15, 3, 2}), At(0, 0, 30)).ok());
  for (int64_t t : {2 * kScanNs, kScanNs}) {
    auto out = d.Process(MakeScan(t, {15, 3, 2}), At(0, 0, 30));
    EXPECT_EQ(out.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(out.status().message(), HasSubstr("not after the previous scan"));
  }
}

TEST(DetectorTest, RejectsBadPoses) {
  Detector d = MakeDetector("O");
  Pose nan_position = At(std::nan(""), 0, 0);
  auto a = d.Process(MakeScan(kScanNs, {15, 3, 2}), nan_position);
  EXPECT_EQ(a.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(a.status().message(), HasSubstr("position"));

  Pose non_unit = At(0, 0, 0);
  non_unit.orientation = Eigen::Quaterniond(2, 0, 0, 0);
  auto b = d.Process(MakeScan(kScanNs, {15, 3, 2}), non_unit);
  EXPECT_EQ(b.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(b.status().message(), HasSubstr("not unit"));

  Pose nan_quaternion = At(0, 0, 0);
  nan_quaternion.orientation = Eigen::Quaterniond(std::nan(""), 0, 0, 0);
  auto c = d.Process(MakeScan(kScanNs, {15, 3, 2}), nan_quaternion);
  EXPECT_EQ(c.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(c.status().message(), HasSubstr("quaternion"));
}

TEST(DetectorTest, RefusesTenMillionPointsWithoutProcessingThem) {
  Detector d = MakeDetector("MR");
  Scan huge;
  huge.t_ns = kScanNs;
  huge.points.assign(10'000'000, {1, 2, 3, 0});
  auto out = d.Process(huge, At(0, 0, 0));
  EXPECT_EQ(out.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(out.status().message(), HasSubstr("10000000 points"));
  EXPECT_THAT(out.status().message(), HasSubstr("max_points"));
}

TEST(DetectorTest, RejectsTimeOffsetsThatDoNotMatchThePoints) {
  Detector d = MakeDetector("O");
  Scan s = MakeScan(kScanNs, {15, 3, 2});
  s.time_offset_ns.assign(3, 0);
  auto out = d.Process(s, At(0, 0, 0));
  EXPECT_EQ(out.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(out.status().message(), HasSubstr("time_offset_ns"));
  s.time_offset_ns.assign(s.points.size(), 5);
  EXPECT_TRUE(d.Process(s, At(0, 0, 0)).ok());
}

TEST(DetectorTest, ARejectedScanLeavesTheStateUntouched) {
  // Two detectors see the same good scans; one also gets a rejected scan of
  // every kind in between. Their outputs must stay identical (Layers 2 and 3
  // remember, and so does the last accepted time).
  Detector clean = MakeDetector("MR", [](v1::DetectorConfig* c) { c->set_max_points(5000); });
  Detector bothered = MakeDetector("MR", [](v1::DetectorConfig* c) { c->set_max_points(5000); });
  Pose bad = At(0, 0, 0);
  bad.orientation = Eigen::Quaterniond(0, 0, 0, 0);
  for (int k = 0; k < 6; ++k) {
    const int64_t t = (k + 1) * kScanNs;
    const Scan s = MakeScan(t, {15.0f + 0.3f * k, 3, 2});
    // A bad pose, too many points, mismatched offsets, and (after the first
    // scan) a time that goes back: each between two good scans.
    ASSERT_FALSE(bothered.Process(MakeScan(t, {-8, 0, 0}), bad).ok());
    Scan huge = MakeScan(t, {-8, 0, 0});
    huge.points.resize(5001, huge.points.back());
    EXPECT_EQ(bothered.Process(huge, At(0, 0, 30)).status().code(), absl::StatusCode::kResourceExhausted);
    Scan offsets = MakeScan(t, {-8, 0, 0});
    offsets.time_offset_ns.assign(2, 0);
    EXPECT_EQ(bothered.Process(offsets, At(0, 0, 30)).status().code(), absl::StatusCode::kInvalidArgument);
    if (k > 0) {
      EXPECT_EQ(bothered.Process(MakeScan(t - 2 * kScanNs, {-8, 0, 0}), At(0, 0, 30)).status().code(),
                absl::StatusCode::kInvalidArgument);
    }
    auto a = clean.Process(s, At(0, 0, 30));
    auto b = bothered.Process(s, At(0, 0, 30));
    ASSERT_TRUE(a.ok() && b.ok());
    ASSERT_EQ(a->detections.size(), b->detections.size()) << "scan " << k;
    for (size_t i = 0; i < a->detections.size(); ++i) {
      EXPECT_EQ(a->detections[i].position_global, b->detections[i].position_global);
    }
  }
}

TEST(DetectorTest, CreateRejectsInvalidConfigs) {
  v1::DetectorConfig c;
  c.mutable_clustering()->set_voxel_size(-1);
  auto d = Detector::Create(c);
  EXPECT_EQ(d.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(d.status().message(), HasSubstr("clustering.voxel_size"));
}

TEST(DetectorTest, PerPointEpsModeRuns) {
  Detector d = MakeDetector("C", [](v1::DetectorConfig* c) {
    c->mutable_clustering()->set_eps_mode(v1::EPS_PER_POINT_RANGE);
  });
  auto out = d.Process(MakeScan(kScanNs, {25, 3, 2}), At(0, 0, 30));
  ASSERT_TRUE(out.ok());
  EXPECT_EQ(out->detections.size(), 1u);
}

}  // namespace
}  // namespace uavtrack::detect

namespace uavtrack::detect {
namespace {

TEST(DetectorTest, EveryClusterIsReportedWithItsVerdict) {
  Detector d = MakeDetector("O");
  Scan s = MakeScan(kScanNs, {15, 3, 2});
  // A fragment of a sparsely sampled roof: a two-point cluster with five
  // more returns 1-2 m around it (each too far from the next to cluster).
  const Eigen::Vector3f roof(20, -10, -4);
  s.points.push_back({roof.x(), roof.y(), roof.z(), 30});
  s.points.push_back({roof.x() + 0.2f, roof.y(), roof.z(), 30});
  for (int k = 0; k < 5; ++k) {
    const float a = 1.2f * k;
    s.points.push_back({roof.x() + 1.5f * std::cos(a), roof.y() + 1.5f * std::sin(a), roof.z(), 30});
  }
  auto out = d.Process(s, At(0, 0, 30));
  ASSERT_TRUE(out.ok());
  std::map<Verdict, int> verdicts;
  for (const Candidate& c : out->candidates) ++verdicts[c.verdict];
  EXPECT_EQ(verdicts[Verdict::kAccepted], 1);   // the target
  EXPECT_EQ(verdicts[Verdict::kGeometry], 1);   // the wall
  EXPECT_EQ(verdicts[Verdict::kClearance], 1);  // the roof fragment
  ASSERT_EQ(out->detections.size(), 1u);
  EXPECT_NEAR(out->detections[0].position_sensor.x(), 15.1, 0.03);
  // Without the clearance check (the paper's Layer 1), the fragment passes.
  Detector paper = MakeDetector("O", [](v1::DetectorConfig* c) { c->mutable_geometry()->set_clearance(0); });
  EXPECT_EQ(paper.Process(s, At(0, 0, 30))->detections.size(), 2u);
}

TEST(DetectorTest, VerdictsNameTheRejectingLayer) {
  Detector d = MakeDetector("MR");
  ASSERT_TRUE(d.Process(MakeScan(kScanNs, {15, 3, 2}), At(0, 0, 30)).ok());
  // Next scan: the target jumped 8 m (Layer 2) ...
  auto jumped = d.Process(MakeScan(2 * kScanNs, {15, 11, 2}), At(0, 0, 30));
  ASSERT_TRUE(jumped.ok());
  int jump = 0;
  for (const Candidate& c : jumped->candidates) jump += c.verdict == Verdict::kJump;
  EXPECT_EQ(jump, 1);
  // ... and back where it was first seen: within reach of nothing in the
  // previous scan but the jumped one (8 m away), so Layer 2 again.
  auto back = d.Process(MakeScan(3 * kScanNs, {15, 3, 2}), At(0, 0, 30));
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->stats.rejected_jump, 1);
  // Staying put now: Layer 2 passes, and two earlier scans (the first and
  // the third) hold a candidate within d_cons: Layer 3 accepts (m = 2).
  auto stay = d.Process(MakeScan(4 * kScanNs, {15, 3, 2}), At(0, 0, 30));
  ASSERT_TRUE(stay.ok());
  EXPECT_EQ(stay->stats.rejected_jump, 0);
  EXPECT_EQ(stay->stats.rejected_consistency, 0);  // scans 1 and 3 hold it
  EXPECT_EQ(stay->detections.size(), 1u);
}

// The sparse regime's preset on a scene the tests can reason about: a wall
// 12 m away of 400 returns a scan, a stretch of ground 6 m below, and what
// each test adds, seen from a sensor at rest.
Scan SparseScene(int64_t k, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Scan s;
  s.t_ns = k * kScanNs;
  s.sensor_id = "mid360";
  for (int i = 0; i < 400; ++i) s.points.push_back({12.0f, -3.0f + 6.0f * u(rng), -6.0f + 8.0f * u(rng), 50});
  for (int i = 0; i < 300; ++i) s.points.push_back({-8.0f + 16.0f * u(rng), -8.0f + 16.0f * u(rng), -6.0f, 5});
  return s;
}

int CountVerdict(const DetectorOutput& out, Verdict verdict) {
  int n = 0;
  for (const Candidate& c : out.candidates) n += c.verdict == verdict;
  return n;
}

TEST(DetectorTest, WithTheStaticSceneModelASingleReturnInFreeAirIsADetectionAfterTheWarmUp) {
  Detector d = MakeDetector(config::kDefaultPreset);
  std::mt19937_64 rng(11);
  const Pose pose = At(0, 0, 0);
  int warmup = 0;
  for (int k = 1; k <= 80; ++k) {
    Scan scan = SparseScene(k, rng);
    // A UAV's single return every second scan, moving 0.2 m a scan.
    if (k % 2 == 0) scan.points.push_back({8.0f, -4.0f + 0.1f * k, 1.0f, 10});
    auto out = d.Process(scan, pose);
    ASSERT_TRUE(out.ok()) << out.status();
    if (k <= 50) {
      EXPECT_TRUE(out->detections.empty()) << "scan " << k << ": the map knows nothing yet";
      warmup += CountVerdict(*out, Verdict::kWarmup);
      continue;
    }
    // The wall and the ground are background: only the UAV remains.
    ASSERT_EQ(out->detections.size(), k % 2 == 0 ? 1u : 0u) << "scan " << k;
    if (k % 2 == 0) {
      EXPECT_EQ(out->detections[0].point_count, 1);
      EXPECT_NEAR(out->detections[0].position_global.x(), 8.0, 1e-6);
    }
    EXPECT_GE(out->stats.background_points, 690) << "scan " << k;
  }
  EXPECT_GT(warmup, 0);
}

TEST(DetectorTest, WithTheStaticSceneModelWhatStandsOnTheGroundIsNotADetection) {
  Detector d = MakeDetector(config::kDefaultPreset);
  std::mt19937_64 rng(12);
  int grounded = 0, detections = 0;
  for (int k = 1; k <= 80; ++k) {
    Scan scan = SparseScene(k, rng);
    // A walker's head 1.7 m above the ground, one return, walking.
    if (k > 50) scan.points.push_back({3.0f, -4.0f + 0.12f * (k - 50), -4.3f, 10});
    auto out = d.Process(scan, At(0, 0, 0));
    ASSERT_TRUE(out.ok()) << out.status();
    if (k > 50) grounded += CountVerdict(*out, Verdict::kGrounded);
    detections += static_cast<int>(out->detections.size());
  }
  EXPECT_EQ(detections, 0);
  EXPECT_EQ(grounded, 30);
}

TEST(DetectorTest, WithTheStaticSceneModelALevelSurfaceSeenFromBelowIsNoFloor) {
  // An upright sensor low on a mast: no ground in view, a wall 12 m away,
  // and a level underside 4 m above the sensor (an eave, a crown), beside
  // which a UAV flies at its height. Nobody stands on what is seen from
  // below, so the UAV is not grounded.
  Detector d = MakeDetector(config::kDefaultPreset);
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  int grounded = 0, detections = 0;
  for (int k = 1; k <= 80; ++k) {
    Scan scan;
    scan.t_ns = k * kScanNs;
    scan.sensor_id = "mid360";
    for (int i = 0; i < 400; ++i) scan.points.push_back({12.0f, -3.0f + 6.0f * u(rng), -1.0f + 8.0f * u(rng), 50});
    for (int i = 0; i < 300; ++i) scan.points.push_back({-8.0f + 8.0f * u(rng), -8.0f + 16.0f * u(rng), 4.0f, 5});
    if (k > 50) scan.points.push_back({4.0f, -4.0f + 0.12f * (k - 50), 4.5f, 10});
    auto out = d.Process(scan, At(0, 0, 0));
    ASSERT_TRUE(out.ok()) << out.status();
    grounded += CountVerdict(*out, Verdict::kGrounded);
    detections += static_cast<int>(out->detections.size());
  }
  EXPECT_EQ(grounded, 0);
  EXPECT_EQ(detections, 30);
}

// A wall the map has learned, then a sparse facade 18-28 m away that comes
// into view at 6 s (12 returns over 60 square metres a scan: DBSCAN cuts
// it into single returns), beside two UAVs 2 m apart that give one return
// each per scan. Returns the detections on the facade and on the UAVs, and
// the candidates rejected by the clearance check.
struct NewFacadeCounts {
  int on_facade = 0;
  int on_uavs = 0;
  int clearance = 0;
};
NewFacadeCounts RunNewFacade(Detector& d) {
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  NewFacadeCounts counts;
  for (int k = 1; k <= 80; ++k) {
    Scan scan;
    scan.t_ns = k * kScanNs;
    scan.sensor_id = "mid360";
    for (int i = 0; i < 400; ++i) scan.points.push_back({12.0f, -3.0f + 6.0f * u(rng), -1.0f + 4.0f * u(rng), 50});
    if (k > 60) {
      for (int i = 0; i < 12; ++i) scan.points.push_back({25.0f, 10.0f + 10.0f * u(rng), 6.0f * u(rng), 20});
      scan.points.push_back({8.0f, 6.0f, 2.0f, 10});
      scan.points.push_back({8.0f, 8.0f, 2.0f, 10});
    }
    auto out = d.Process(scan, At(0, 0, 0));
    EXPECT_TRUE(out.ok()) << out.status();
    if (!out.ok()) return counts;
    counts.clearance += CountVerdict(*out, Verdict::kClearance);
    for (const Detection& det : out->detections) {
      (det.position_global.x() > 20.0 ? counts.on_facade : counts.on_uavs) += 1;
    }
  }
  return counts;
}

TEST(DetectorTest, WithTheStaticSceneModelASurfaceComingIntoViewIsAFragmentAndAnotherUavIsNot) {
  Detector d = MakeDetector(config::kDefaultPreset);
  const NewFacadeCounts counts = RunNewFacade(d);
  // Of its 240 returns, those at the facade's edge with too few neighbours
  // pass (5 here), as in the families (the rule answers about two thirds of
  // patrol's false detections).
  EXPECT_LE(counts.on_facade, 10);
  EXPECT_EQ(counts.on_uavs, 40);  // both, in each of the 20 scans
  EXPECT_GE(counts.clearance, 150);
  // Judged by count instead (S1's rule: more than 3 foreign returns within
  // 2 m) or not at all, the facade's single returns are detections.
  Detector unchecked = MakeDetector(config::kDefaultPreset, [](v1::DetectorConfig* c) {
    c->mutable_geometry()->set_foreign_extent(0.0);
    c->mutable_geometry()->set_clearance(0.0);
  });
  EXPECT_GT(RunNewFacade(unchecked).on_facade, 100);
  Detector counted = MakeDetector(config::kDefaultPreset, [](v1::DetectorConfig* c) {
    c->mutable_geometry()->set_foreign_extent(0.0);
    c->mutable_geometry()->set_clearance(2.0);
    c->mutable_geometry()->set_max_foreign(3);
  });
  EXPECT_GT(RunNewFacade(counted).on_facade, 100);
}

TEST(DetectorTest, WithTheStaticSceneModelStructureJustUncoveredIsHidden) {
  Detector d = MakeDetector(config::kDefaultPreset);
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  int hidden = 0, accepted_behind = 0, accepted_open = 0;
  // The second after the uncovering, as long as hidden_window reaches back.
  for (int k = 1; k <= 90; ++k) {
    Scan scan = SparseScene(k, rng);
    if (k <= 80) {
      // A truck 11 m away, densely seen, in front of ...
      for (int i = 0; i < 400; ++i) scan.points.push_back({11.0f, -1.0f + 3.0f * u(rng), -2.0f + 4.0f * u(rng), 40});
    } else {
      // ... a sparse post 20 m away, first seen when the truck has left at 8 s;
      if (k % 2 == 0) scan.points.push_back({20.0f, 0.5f, 0.3f, 30});
      // and a UAV in the open beside the wall, never behind anything.
      if (k % 2 == 1) scan.points.push_back({9.0f, 5.5f, 1.0f, 10});
    }
    auto out = d.Process(scan, At(0, 0, 0));
    ASSERT_TRUE(out.ok()) << out.status();
    hidden += CountVerdict(*out, Verdict::kHidden);
    for (const Detection& det : out->detections) {
      (det.position_global.x() > 15.0 ? accepted_behind : accepted_open) += 1;
    }
  }
  EXPECT_EQ(accepted_behind, 0);
  EXPECT_EQ(hidden, 5);
  EXPECT_EQ(accepted_open, 5);
}

}  // namespace
}  // namespace uavtrack::detect
