// Speed of the detector on one realistic Mid-360 frame (20,000 returns:
// ground, courtyard walls, five sparse targets; the observer 14 m up as in
// flight, or 10 m up with the ground on h_min), stage by stage and whole,
// and of PCL's EuclideanClusterExtraction on the same points with the same
// tolerance. The clustering comparison is only reported when both give the
// identical partition at min_pts = 1. Figures: bench/README.md.
#include <algorithm>
#include <map>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "lib/detect/cluster_shape.h"
#include "lib/detect/dbscan.h"
#include "lib/detect/detector.h"
#include "lib/detect/point_grid.h"
#include "lib/detect/roi_filter.h"
#include "lib/detect/voxel_downsample.h"
#include "lib/sim/benchmark_frame.h"
#include "tests/testing/pcl_reference.h"

namespace uavtrack {
namespace {

using Points = std::vector<Eigen::Vector3f>;

// The frame and the intermediate clouds of the MR preset, computed once.
struct Inputs {
  sim::SimFrame frame;
  v1::DetectorConfig config;
  Points roi;     // after the ROI filter
  Points voxels;  // after the voxel grid
  float eps = 0;
};

// Per observer height (m): 14 as in flight, 10 with the ground on h_min.
const Inputs& GetInputs(int observer_height_m) {
  static auto* cache = new std::map<int, Inputs>;
  auto found = cache->find(observer_height_m);
  if (found != cache->end()) return found->second;
  Inputs* in = &(*cache)[observer_height_m];
  {
    in->frame = sim::MakeBenchmarkFrame(1, observer_height_m).value();
    in->config = config::ResolveDetectorConfig(config::DetectorPreset("MR").value()).value();
    const detect::RoiResult roi =
        detect::ApplyRoiFilter(in->config.roi(), in->frame.scan.points, in->frame.sensor_pose.orientation);
    in->roi = roi.points;
    in->voxels = detect::VoxelDownsample(in->roi, in->config.clustering().voxel_size()).value();
    in->eps = static_cast<float>(detect::AdaptiveEps(in->config.clustering(), roi.mean_range));
  }
  return *in;
}

// Benchmarks take the observer height as their first argument.
const Inputs& InputsFor(const benchmark::State& state) {
  return GetInputs(static_cast<int>(state.range(0)));
}

// Second argument: 0 = the ROI cloud (before the voxel grid), 1 = the voxels.
const Points& CloudFor(const benchmark::State& state) {
  return state.range(1) == 0 ? InputsFor(state).roi : InputsFor(state).voxels;
}

void BM_RoiFilter(benchmark::State& state) {
  const Inputs& in = InputsFor(state);
  for (auto _ : state) {
    auto r = detect::ApplyRoiFilter(in.config.roi(), in.frame.scan.points, in.frame.sensor_pose.orientation);
    benchmark::DoNotOptimize(r);
  }
  state.counters["points_in"] = static_cast<double>(in.frame.scan.points.size());
  state.counters["points_out"] = static_cast<double>(in.roi.size());
}
BENCHMARK(BM_RoiFilter)->Arg(14)->Arg(10)->ArgName("observer_m")->Unit(benchmark::kMicrosecond);

void BM_VoxelDownsample(benchmark::State& state) {
  const Inputs& in = InputsFor(state);
  for (auto _ : state) {
    auto v = detect::VoxelDownsample(in.roi, in.config.clustering().voxel_size());
    benchmark::DoNotOptimize(v);
  }
  state.counters["points_in"] = static_cast<double>(in.roi.size());
  state.counters["voxels"] = static_cast<double>(in.voxels.size());
}
BENCHMARK(BM_VoxelDownsample)->Arg(14)->Arg(10)->ArgName("observer_m")->Unit(benchmark::kMicrosecond);

// A warm DbscanClusterer, as the detector keeps one across scans.
void BM_Dbscan(benchmark::State& state) {
  const Inputs& in = InputsFor(state);
  const Points& cloud = CloudFor(state);
  const int min_pts = static_cast<int>(state.range(2));
  detect::DbscanClusterer clusterer;
  for (auto _ : state) {
    const detect::Clustering& c = clusterer.Run(cloud, in.eps, min_pts);
    benchmark::DoNotOptimize(&c);
  }
  state.counters["points"] = static_cast<double>(cloud.size());
  state.counters["clusters"] = detect::Dbscan(cloud, in.eps, min_pts).num_clusters();
}
BENCHMARK(BM_Dbscan)
    ->ArgsProduct({{14, 10}, {0, 1}, {1, 2}})
    ->ArgNames({"observer_m", "voxelised", "min_pts"})
    ->Unit(benchmark::kMicrosecond);

// The spatial index alone, on the voxels; cell side in cm, reach of the
// neighbour ranges.
void BM_PointGrid(benchmark::State& state) {
  const Inputs& in = InputsFor(state);
  const double side = state.range(1) / 100.0;
  const int reach = static_cast<int>(state.range(2));
  int cells = 0;
  detect::PointGrid grid;
  for (auto _ : state) {
    grid.Assign(in.voxels, side);
    if (reach > 0) grid.BuildNeighbourRanges(reach);
    cells = grid.num_cells();
    benchmark::DoNotOptimize(grid);
  }
  state.counters["cells"] = cells;
}
BENCHMARK(BM_PointGrid)
    ->ArgsProduct({{14}, {80, 200}, {0, 1}})
    ->ArgNames({"observer_m", "side_cm", "reach"})
    ->Unit(benchmark::kMicrosecond);

void BM_PclEuclideanClusterExtraction(benchmark::State& state) {
  const Inputs& in = InputsFor(state);
  const Points& cloud = CloudFor(state);
  if (testing_util::PartitionOf(detect::Dbscan(cloud, in.eps, 1)) !=
      testing_util::PclEuclideanClusters(cloud, in.eps)) {
    state.SkipWithError("DBSCAN(min_pts = 1) and PCL disagree: no comparison");
    return;
  }
  for (auto _ : state) {
    auto c = testing_util::RunPclEuclideanClusterExtraction(cloud, in.eps);
    benchmark::DoNotOptimize(c);
  }
  state.counters["points"] = static_cast<double>(cloud.size());
  state.counters["clusters"] =
      static_cast<double>(testing_util::RunPclEuclideanClusterExtraction(cloud, in.eps).size());
}
BENCHMARK(BM_PclEuclideanClusterExtraction)
    ->ArgsProduct({{14, 10}, {0, 1}})
    ->ArgNames({"observer_m", "voxelised"})
    ->Unit(benchmark::kMicrosecond);

void BM_ClusterShapesAndLayerOne(benchmark::State& state) {
  const Inputs& in = InputsFor(state);
  const detect::Clustering clusters = detect::Dbscan(in.voxels, in.eps, in.config.clustering().min_pts());
  for (auto _ : state) {
    int passed = 0;
    for (int c = 0; c < clusters.num_clusters(); ++c) {
      const detect::ClusterShape shape = detect::MeasureCluster(in.voxels, clusters.cluster(c));
      passed += shape.count <= in.config.geometry().n_max() && shape.extent.maxCoeff() < in.config.geometry().e_max();
    }
    benchmark::DoNotOptimize(passed);
  }
  state.counters["clusters"] = clusters.num_clusters();
}
BENCHMARK(BM_ClusterShapesAndLayerOne)->Arg(14)->Arg(10)->ArgName("observer_m")->Unit(benchmark::kMicrosecond);

// The whole Detector::Process for a preset, Layers 2 and 3 included (the
// same frame every 100 ms, so the history holds real candidates). A preset
// with a static-scene model first sees the frame for 10 s: the map has
// learned it (the steady state of a hovering observer), so this measures
// the map's per-return cost with nearly every return explained.
void BM_Detector(benchmark::State& state, const char* preset, bool per_point_eps) {
  const Inputs& in = InputsFor(state);
  v1::DetectorConfig config = config::DetectorPreset(preset).value();
  if (per_point_eps) config.mutable_clustering()->set_eps_mode(v1::EPS_PER_POINT_RANGE);
  detect::Detector detector = detect::Detector::Create(config).value();
  Scan scan = in.frame.scan;
  const auto process = [&] {
    scan.t_ns += 100'000'000;
    return detector.Process(scan, in.frame.sensor_pose);
  };
  if (detector.static_map() != nullptr) {
    for (int warm = 0; warm < 100; ++warm) (void)process();
  }
  int detections = 0;
  for (auto _ : state) {
    auto out = process();
    detections = out->stats.detections;
    benchmark::DoNotOptimize(out);
  }
  state.counters["points"] = static_cast<double>(scan.points.size());
  state.counters["detections"] = detections;
  if (detector.static_map() != nullptr) state.counters["map_MB"] = detector.static_map()->stats().bytes / 1e6;
}
BENCHMARK_CAPTURE(BM_Detector, MR, "MR", false)->Arg(14)->Arg(10)->ArgName("observer_m")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Detector, S1, "S1", false)->Arg(14)->Arg(10)->ArgName("observer_m")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Detector, B, "B", false)->Arg(14)->Arg(10)->ArgName("observer_m")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Detector, C_per_point_eps, "C", true)->Arg(14)->Arg(10)->ArgName("observer_m")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Detector, SM, "SM", false)->Arg(14)->Arg(10)->ArgName("observer_m")->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace uavtrack

BENCHMARK_MAIN();
