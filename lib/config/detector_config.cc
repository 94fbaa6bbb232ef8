#include "lib/config/detector_config.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "lib/config/field_checks.h"
#include "lib/config/proto_file.h"
#include "lib/core/status_macros.h"

namespace uavtrack::config {
namespace {

using config::CheckAbove;
using config::CheckInRange;
using config::CheckIntInRange;

struct PresetRow {
  const char* name;
  double eps0;
  int min_pts;
  double voxel_size;
  double alpha;
  bool consistency;
  bool geometry;
};

// Table I (real flight) and Table II (simulation). alpha for C and D: the
// paper says only "non-zero"; see the field's comment in the proto. B has
// Layer 1 off: the paper's note calls it the failure "without geometric
// validation". Table II gives no voxel size ("fixed by the simulation sensor
// model"); 0.05 m is the middle of Table I's range.
constexpr PresetRow kPresets[] = {
    {"O", 0.60, 2, 0.05, 0.00, false, true},
    {"A", 0.45, 3, 0.04, 0.00, false, true},
    {"B", 0.70, 2, 0.06, 0.00, false, false},
    {"C", 0.60, 2, 0.04, 0.02, false, true},
    {"D", 0.55, 2, 0.05, 0.02, false, true},
    {"S1", 0.80, 1, 0.06, 0.00, true, true},
    {"S4", 0.50, 4, 0.04, 0.00, true, true},
    {"MR", 0.80, 2, 0.07, 0.00, true, true},
    {"A_s", 0.50, 3, 0.05, 0.00, false, true},
    {"B_s", 0.40, 2, 0.05, 0.00, false, true},
    {"C_s", 0.45, 3, 0.05, 0.00, false, true},
};

// The paper's reference range for every configuration.
constexpr double kPaperRRef = 10.0;

// The presets of the sparse regime, beside the paper's: S1's clustering
// (min_pts 1: a single return is a cluster), the static-scene model (its
// defaults), Layer 1's size and extent limits kept and its clearance check
// judging what the map leaves unexplained by its spread, Layer 2 off (at a
// return in every second scan the previous scan rarely holds the target: it
// lost 40 % of true clusters on outside logs), the ROI out to the Mid-360's
// 40 m and with no floor (the map learns the ground and the floor test
// replaces h_min). SM leaves the
// temporal evidence to the tracker; SM_L3 keeps Layer 3 at one earlier
// candidate within d_cons in k scans. docs/static_scene_model.md has their
// measurements.
struct RegimePreset {
  const char* name;
  bool consistency;
};
constexpr RegimePreset kRegimePresets[] = {{"SM", false}, {"SM_L3", true}};

DetectorConfig RegimeConfig(const RegimePreset& row) {
  DetectorConfig config;
  config.set_preset(row.name);
  auto* clustering = config.mutable_clustering();
  clustering->set_eps0(0.80);
  clustering->set_min_pts(1);
  clustering->set_voxel_size(0.06);
  clustering->set_alpha(0.0);
  clustering->set_r_ref(kPaperRRef);
  config.mutable_roi()->set_r_max(40.0);
  config.mutable_roi()->set_h_min(-1000.0);
  // What the map has not learned yet, clear of the candidate, tells a
  // fragment by its spread, not by its count: another UAV gives 0-3 returns
  // within 4 m as well, but over less than 1 m.
  config.mutable_geometry()->set_clearance(4.0);
  config.mutable_geometry()->set_max_foreign(1 << 30);
  config.mutable_geometry()->set_foreign_extent(1.0);
  config.mutable_jump()->set_enabled(false);
  config.mutable_consistency()->set_enabled(row.consistency);
  if (row.consistency) config.mutable_consistency()->set_m(1);
  config.mutable_static_map()->set_enabled(true);
  return config;
}

absl::Status ValidateStaticMapConfig(const v1::StaticMapConfig& m) {
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("static_map.cell_size", m.cell_size(), 0.05, 100.0));
  // A floor of zero would let a cell of coplanar returns have a singular
  // covariance.
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("static_map.sigma_floor", m.sigma_floor(), 1e-3, 10.0));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("static_map.explain_sigmas", m.explain_sigmas(), 0.0, 100.0));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("static_map.learn_sigmas", m.learn_sigmas(), 0.0, 100.0));
  UAVTRACK_RETURN_IF_ERROR(CheckIntInRange("static_map.max_weight", m.max_weight(), 2, 1 << 20));
  UAVTRACK_RETURN_IF_ERROR(CheckIntInRange("static_map.persist_scans", m.persist_scans(), 1, 65535));
  // Persistence is read off the last 64 slots of 100 ms.
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("static_map.persist_s", m.persist_s(), 0.0, 6.3));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("static_map.gap_s", m.gap_s(), 0.0, 1e4));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("static_map.structure_extent", m.structure_extent(), 0.0, 1000.0));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("static_map.touch_gap", m.touch_gap(), 0.0, 100.0));
  UAVTRACK_RETURN_IF_ERROR(CheckIntInRange("static_map.free_checks", m.free_checks(), 1, 255));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("static_map.free_margin", m.free_margin(), 0.0, 100.0));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("static_map.free_margin_per_m", m.free_margin_per_m(), 0.0, 10.0));
  UAVTRACK_RETURN_IF_ERROR(CheckIntInRange("static_map.checks_per_scan", m.checks_per_scan(), 0, 10'000'000));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("static_map.idle_s", m.idle_s(), 0.0, 1e6));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("static_map.forget_s", m.forget_s(), 0.0, 1e6));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("static_map.keep_margin", m.keep_margin(), 0.0, 1e4));
  UAVTRACK_RETURN_IF_ERROR(CheckIntInRange("static_map.max_cells", m.max_cells(), 1, 1 << 26));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("static_map.warmup_s", m.warmup_s(), 0.0, 1e4));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("static_map.ground_clearance", m.ground_clearance(), 0.0, 100.0));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("static_map.mask_radius", m.mask_radius(), 0.0, 100.0));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("static_map.surface_sigma", m.surface_sigma(), 0.0, 100.0));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("static_map.coactive_s", m.coactive_s(), 0.0, 1e4));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("static_map.support_depth", m.support_depth(), 0.0, 100.0));
  UAVTRACK_RETURN_IF_ERROR(CheckIntInRange("static_map.support_scans", m.support_scans(), 0, 100));
  UAVTRACK_RETURN_IF_ERROR(CheckIntInRange("static_map.hidden_scans", m.hidden_scans(), 0, 100));
  return CheckIntInRange("static_map.hidden_window", m.hidden_window(), 0, 100);
}

}  // namespace

const std::vector<std::string>& DetectorPresetNames() {
  static const auto* names = [] {
    auto* v = new std::vector<std::string>;
    for (const PresetRow& row : kPresets) v->push_back(row.name);
    for (const RegimePreset& row : kRegimePresets) v->push_back(row.name);
    return v;
  }();
  return *names;
}

absl::StatusOr<DetectorConfig> DetectorPreset(absl::string_view name) {
  for (const PresetRow& row : kPresets) {
    if (name != row.name) continue;
    DetectorConfig config;
    config.set_preset(row.name);
    auto* clustering = config.mutable_clustering();
    clustering->set_eps0(row.eps0);
    clustering->set_min_pts(row.min_pts);
    clustering->set_voxel_size(row.voxel_size);
    clustering->set_alpha(row.alpha);
    clustering->set_r_ref(kPaperRRef);
    config.mutable_geometry()->set_enabled(row.geometry);
    config.mutable_consistency()->set_enabled(row.consistency);
    return config;
  }
  for (const RegimePreset& row : kRegimePresets) {
    if (name == row.name) return RegimeConfig(row);
  }
  return absl::InvalidArgumentError(absl::StrCat("preset = \"", name, "\": unknown; known presets: ",
                                          absl::StrJoin(DetectorPresetNames(), ", ")));
}

absl::Status ValidateDetectorConfig(const DetectorConfig& c) {
  const auto& roi = c.roi();
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("roi.h_min", roi.h_min(), -1e4, 1e4));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("roi.r_max", roi.r_max(), 1e-3, 1e4));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("roi.r_excl", roi.r_excl(), 0.0, 1e4));
  UAVTRACK_RETURN_IF_ERROR(
      CheckInRange("roi.excl_half_height", roi.excl_half_height(), 0.0, 1e4));

  const auto& cl = c.clustering();
  // Below 1 mm a voxel is finer than the sensor's 2 cm range noise and the
  // voxel grid degenerates into copying the cloud.
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("clustering.voxel_size", cl.voxel_size(), 1e-3, 100.0));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("clustering.eps0", cl.eps0(), 1e-3, 100.0));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("clustering.alpha", cl.alpha(), 0.0, 10.0));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("clustering.r_ref", cl.r_ref(), 0.0, 1e4));
  UAVTRACK_RETURN_IF_ERROR(CheckIntInRange("clustering.min_pts", cl.min_pts(), 1, 100000));

  const auto& g = c.geometry();
  UAVTRACK_RETURN_IF_ERROR(CheckIntInRange("geometry.n_min", g.n_min(), 1, 1 << 30));
  UAVTRACK_RETURN_IF_ERROR(CheckIntInRange("geometry.n_max", g.n_max(), g.n_min(), 1 << 30));
  UAVTRACK_RETURN_IF_ERROR(CheckAbove("geometry.e_max", g.e_max(), 0.0, false));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("geometry.clearance", g.clearance(), 0.0, 100.0));
  UAVTRACK_RETURN_IF_ERROR(CheckIntInRange("geometry.max_foreign", g.max_foreign(), 0, 1 << 30));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("geometry.foreign_extent", g.foreign_extent(), 0.0, 100.0));

  const auto& j = c.jump();
  UAVTRACK_RETURN_IF_ERROR(CheckAbove("jump.tau_min", j.tau_min(), 0.0, true));
  UAVTRACK_RETURN_IF_ERROR(CheckAbove("jump.v_max", j.v_max(), 0.0, true));

  const auto& k = c.consistency();
  UAVTRACK_RETURN_IF_ERROR(CheckIntInRange("consistency.k", k.k(), 1, 1000));
  UAVTRACK_RETURN_IF_ERROR(CheckIntInRange("consistency.m", k.m(), 1, k.k()));
  UAVTRACK_RETURN_IF_ERROR(CheckAbove("consistency.d_cons", k.d_cons(), 0.0, false));
  UAVTRACK_RETURN_IF_ERROR(CheckAbove("consistency.t_cons", k.t_cons(), 0.0, false));

  UAVTRACK_RETURN_IF_ERROR(CheckIntInRange("max_points", c.max_points(), 1, 1 << 30));
  return ValidateStaticMapConfig(c.static_map());
}

absl::StatusOr<DetectorConfig> ResolveDetectorConfig(const DetectorConfig& overrides) {
  DetectorConfig config;
  if (overrides.has_preset() && !overrides.preset().empty()) {
    UAVTRACK_ASSIGN_OR_RETURN(config, DetectorPreset(overrides.preset()));
  }
  // proto2 presence: only the fields the caller set replace the preset's.
  config.MergeFrom(overrides);
  UAVTRACK_RETURN_IF_ERROR(ValidateDetectorConfig(config));
  return config;
}

absl::StatusOr<DetectorConfig> LoadDetectorConfig(const std::string& path) {
  DetectorConfig overrides;
  UAVTRACK_RETURN_IF_ERROR(config::ReadProtoFile(path, &overrides));
  absl::StatusOr<DetectorConfig> resolved = ResolveDetectorConfig(overrides);
  if (!resolved.ok()) {
    return absl::Status(resolved.status().code(),
                        absl::StrCat(path, ": ", resolved.status().message()));
  }
  return resolved;
}

}  // namespace uavtrack::config
