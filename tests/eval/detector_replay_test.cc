#include "lib/eval/detector_replay.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/eval/tracker_replay.h"
#include "lib/io/detection_file.h"
#include "lib/io/recorded_log.h"
#include "lib/sim/flight_scenario.h"
#include "tests/testing/double_bits.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::eval {
namespace {

using testing_util::IsOk;

// A short simulated flight, kept in memory and written as a recorded log.
struct ShortFlight {
  std::vector<sim::SimFrame> frames;
  std::string log_dir;
};

const ShortFlight& Flight() {
  static const ShortFlight* flight = [] {
    auto* f = new ShortFlight;
    sim::FlightOptions options;
    options.num_scans = 60;
    options.mocap_path = std::string(UAVTRACK_MOCAP_DIR) + "/holybro_track_1.csv";
    auto scenario = sim::CreateFlightScenario(options);
    EXPECT_THAT(scenario, IsOk());
    f->log_dir = testing_util::MakeTempDir() + "/flight";
    auto writer = io::RecordedLogWriter::Create(f->log_dir, {});
    EXPECT_THAT(writer, IsOk());
    for (int k = 0; k < options.num_scans; ++k) {
      f->frames.push_back(scenario->Next().value());
      const sim::SimFrame& frame = f->frames.back();
      EXPECT_THAT(writer->Add(frame.scan, frame.sensor_pose, frame.truth), IsOk());
    }
    EXPECT_THAT(writer->Finish(), IsOk());
    return f;
  }();
  return *flight;
}

TEST(DetectorReplayTest, EqualsADirectDetectorRunOnTheSameScans) {
  // The replay reads the scans back from disk; running the detector on the
  // in-memory frames must give the same detections (the log keeps points
  // bit for bit and poses to 1e-9).
  const ShortFlight& flight = Flight();
  auto log = io::RecordedLog::Open(flight.log_dir);
  ASSERT_THAT(log, IsOk());
  ReplayOptions options;
  options.sensor_id = "mid360-sim";
  std::vector<v1::DetectorConfig> configs = {config::DetectorPreset("S1").value(),
                                                 config::DetectorPreset("O").value()};
  auto replay = ReplayDetectors(*log, configs, options);
  ASSERT_THAT(replay, IsOk());
  ASSERT_EQ(replay->size(), 2u);

  for (size_t c = 0; c < configs.size(); ++c) {
    auto detector = detect::Detector::Create(configs[c]);
    ASSERT_THAT(detector, IsOk());
    std::vector<Detection> direct;
    for (const sim::SimFrame& frame : flight.frames) {
      auto out = detector->Process(frame.scan, frame.sensor_pose);
      ASSERT_THAT(out, IsOk());
      direct.insert(direct.end(), out->detections.begin(), out->detections.end());
    }
    const auto& replayed = (*replay)[c].detections;
    ASSERT_EQ(replayed.size(), direct.size()) << configs[c].preset();
    for (size_t i = 0; i < direct.size(); ++i) {
      EXPECT_EQ(replayed[i].t_ns, direct[i].t_ns);
      EXPECT_EQ(replayed[i].position_sensor, direct[i].position_sensor);
      EXPECT_NEAR((replayed[i].position_global - direct[i].position_global).norm(), 0.0, 1e-6);
    }
  }
  EXPECT_GT((*replay)[0].detections.size(), 0u) << "S1 should find the target in 60 scans";
}

TEST(DetectorReplayTest, MetricsAccountForEveryVisibleTargetAndDetection) {
  const ShortFlight& flight = Flight();
  auto log = io::RecordedLog::Open(flight.log_dir);
  ASSERT_THAT(log, IsOk());
  std::vector<size_t> progress;
  ReplayOptions options;
  options.progress = [&](size_t done, size_t all) {
    EXPECT_EQ(all, 60u);
    progress.push_back(done);
  };
  auto replay = ReplayDetectors(*log, {config::DetectorPreset("S1").value()}, options);
  ASSERT_THAT(replay, IsOk());
  const DetectorReplay& r = (*replay)[0];
  int64_t visible = 0;
  for (const sim::SimFrame& frame : flight.frames)
    for (const TargetTruth& t : frame.truth) visible += t.visible;
  EXPECT_EQ(r.metrics.tp + r.metrics.fn, visible);
  EXPECT_EQ(r.metrics.tp + r.metrics.fp, static_cast<int64_t>(r.detections.size()));
  EXPECT_EQ(r.metrics.frames, 60);
  EXPECT_EQ(r.matched_target.size(), r.detections.size());
  EXPECT_EQ(r.totals.detections, static_cast<int>(r.detections.size()));
  EXPECT_EQ(progress.size(), 60u);
  // The histogram counts one entry per visible target-scan.
  int64_t histogram_total = 0;
  for (const auto& [returns, count] : r.metrics.returns_histogram) histogram_total += count;
  EXPECT_EQ(histogram_total, visible);
}

TEST(DetectorReplayTest, ScansWithoutTruthRowsAreNotScored) {
  // Ground truth for every other scan only (e.g. a 5 Hz reference): the
  // scans without rows must not turn their detections into false positives.
  const ShortFlight& flight = Flight();
  const std::string dir = testing_util::MakeTempDir() + "/half";
  auto writer = io::RecordedLogWriter::Create(dir, {});
  ASSERT_THAT(writer, IsOk());
  for (size_t k = 0; k < flight.frames.size(); ++k) {
    const sim::SimFrame& f = flight.frames[k];
    ASSERT_THAT(writer->Add(f.scan, f.sensor_pose, k % 2 == 0 ? f.truth : std::vector<TargetTruth>{}), IsOk());
  }
  ASSERT_THAT(writer->Finish(), IsOk());
  auto half = io::RecordedLog::Open(dir);
  auto full = io::RecordedLog::Open(flight.log_dir);
  ASSERT_THAT(half, IsOk());
  ASSERT_THAT(full, IsOk());
  const auto s1 = std::vector<v1::DetectorConfig>{config::DetectorPreset("S1").value()};
  const DetectorReplay h = ReplayDetectors(*half, s1, {}).value()[0];
  const DetectorReplay f = ReplayDetectors(*full, s1, {}).value()[0];
  EXPECT_EQ(h.unscored_scans, 30);
  EXPECT_EQ(f.unscored_scans, 0);
  EXPECT_EQ(h.metrics.frames, 30);
  // Same detections; the scored half's counts are at most the full log's.
  EXPECT_EQ(h.detections.size(), f.detections.size());
  EXPECT_LE(h.metrics.fp, f.metrics.fp);
  EXPECT_LE(h.metrics.tp + h.metrics.fp, static_cast<int64_t>(h.detections.size()));
  int64_t scored_detections = 0;
  for (size_t i = 0; i < h.detections.size(); ++i) {
    const int64_t k = (h.detections[i].t_ns - flight.frames[0].scan.t_ns) / 100'000'000;
    scored_detections += k % 2 == 0;
  }
  EXPECT_EQ(h.metrics.tp + h.metrics.fp, scored_detections);
}

TEST(DetectorReplayTest, AnInvalidConfigFailsBeforeAnyScanIsRead) {
  const ShortFlight& flight = Flight();
  auto log = io::RecordedLog::Open(flight.log_dir);
  ASSERT_THAT(log, IsOk());
  v1::DetectorConfig bad;
  bad.mutable_clustering()->set_eps0(-1);
  EXPECT_THAT(ReplayDetectors(*log, {bad}, {}),
              testing_util::StatusIs(absl::StatusCode::kInvalidArgument, "clustering.eps0"));
}

// Every field of two track estimates, the doubles to the last bit.
void ExpectSameTrack(const TrackEstimate& a, const TrackEstimate& b, size_t row) {
  using testing_util::Bits;
  EXPECT_EQ(a.track_id, b.track_id) << "row " << row;
  EXPECT_EQ(a.status, b.status) << "row " << row;
  EXPECT_EQ(a.t_ns, b.t_ns) << "row " << row;
  EXPECT_EQ(a.hits, b.hits) << "row " << row;
  EXPECT_EQ(a.misses, b.misses) << "row " << row;
  EXPECT_EQ(Bits(a.time_since_update_s), Bits(b.time_since_update_s)) << "row " << row;
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(Bits(a.position[k]), Bits(b.position[k])) << "row " << row << " position " << k;
    EXPECT_EQ(Bits(a.velocity[k]), Bits(b.velocity[k])) << "row " << row << " velocity " << k;
    EXPECT_EQ(Bits(a.model_probabilities[k]), Bits(b.model_probabilities[k])) << "row " << row << " mu " << k;
  }
  for (int k = 0; k < 36; ++k) {
    EXPECT_EQ(Bits(a.covariance(k)), Bits(b.covariance(k))) << "row " << row << " covariance " << k;
  }
}

// uavtrack_detect --out, then uavtrack_track --detections, against
// uavtrack_track detecting in memory: the detections CSV keeps every bit, so
// every association gives the very same tracks from the file.
TEST(DetectorReplayTest, TrackingFromTheDetectionsFileEqualsTrackingFromMemory) {
  const ShortFlight& flight = Flight();
  auto log = io::RecordedLog::Open(flight.log_dir);
  ASSERT_THAT(log, IsOk());
  auto replay = ReplayDetectors(*log, {config::DetectorPreset("S1").value()}, {});
  ASSERT_THAT(replay, IsOk());
  const std::vector<Detection>& detections = (*replay)[0].detections;
  ASSERT_FALSE(detections.empty());
  const std::string path = testing_util::MakeTempDir() + "/detections.csv";
  ASSERT_THAT(io::WriteDetectionFile(path, detections), IsOk());
  auto read = io::ReadDetectionFile(path);
  ASSERT_THAT(read, IsOk());
  for (const v1::AssociationMethod method : {v1::ASSOCIATION_HUNGARIAN, v1::ASSOCIATION_JPDA,
                                             v1::ASSOCIATION_JIPDA, v1::ASSOCIATION_JIPDA_STAR}) {
    SCOPED_TRACE(config::AssociationMethodName(method));
    v1::TrackerConfig config;
    config.set_association(method);
    auto from_memory = ReplayTracker(log->ScanTimes(), detections, config);
    auto from_file = ReplayTracker(log->ScanTimes(), *read, config);
    ASSERT_THAT(from_memory, IsOk());
    ASSERT_THAT(from_file, IsOk());
    ASSERT_FALSE(from_memory->tracks.empty());
    ASSERT_EQ(from_file->tracks.size(), from_memory->tracks.size());
    for (size_t i = 0; i < from_memory->tracks.size(); ++i) {
      ExpectSameTrack(from_file->tracks[i], from_memory->tracks[i], i);
    }
  }
}

}  // namespace
}  // namespace uavtrack::eval
