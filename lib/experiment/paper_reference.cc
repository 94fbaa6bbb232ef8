#include "lib/experiment/paper_reference.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "lib/core/status_macros.h"
#include "lib/config/detector_config.h"
#include "lib/sim/scenario_presets.h"

namespace uavtrack::experiment {

const std::vector<PaperDetectionRow>& PaperTableI() {
  static const auto* rows = new std::vector<PaperDetectionRow>{
      {"O", 46, 1, 582, 0.979, 0.073, 7.5, NAN},    {"A", 21, 0, 607, 1.000, 0.033, 3.3, NAN},
      {"B", 124, 45, 504, 0.734, 0.197, 26.9, 2.30}, {"C", 45, 1, 583, 0.978, 0.072, 7.3, NAN},
      {"D", 48, 1, 580, 0.980, 0.076, 7.8, NAN},    {"S1", 189, 58, 439, 0.765, 0.301, 39.3, 0.77},
      {"S4", 28, 0, 600, 1.000, 0.045, 5.6, NAN},   {"MR", 318, 36, 310, 0.891, 0.804, 69.9, 0.63},
  };
  return *rows;
}

const std::vector<PaperTrackingCell>& PaperTableIII() {
  // Row by row as printed: each line is one detector x association across
  // Sc-I, Sc-II, Sc-III, Sc-IV.
  struct Row {
    const char* detector;
    const char* association;
    double cells[4][3];  // mota, rmse, id switches
  };
  static const Row kRows[] = {
      {"A_s", "hungarian", {{0.628, 0.624, 4}, {0.644, 0.760, 10}, {0.556, 0.832, 0}, {0.508, 0.500, 1}}},
      {"A_s", "jpda", {{0.615, 0.678, 0}, {0.608, 0.716, 5}, {0.556, 0.842, 0}, {0.545, 0.579, 0}}},
      {"B_s", "hungarian", {{0.626, 0.712, 7}, {0.603, 0.793, 12}, {0.491, 0.585, 0}, {0.506, 0.511, 1}}},
      {"B_s", "jpda", {{0.602, 0.711, 0}, {0.601, 0.741, 7}, {0.482, 0.583, 0}, {0.529, 0.487, 0}}},
      {"C_s", "hungarian", {{0.626, 0.657, 5}, {0.640, 0.778, 12}, {0.536, 0.838, 0}, {0.507, 0.520, 1}}},
      {"C_s", "jpda", {{0.612, 0.716, 0}, {0.606, 0.740, 7}, {0.544, 0.841, 0}, {0.544, 0.600, 0}}},
  };
  static const auto* cells = [] {
    auto* out = new std::vector<PaperTrackingCell>;
    for (const Row& row : kRows) {
      for (int s = 0; s < 4; ++s) {
        out->push_back({row.detector, row.association, sim::TrackingScenarioNames()[s], row.cells[s][0], row.cells[s][1],
                        static_cast<int>(row.cells[s][2])});
      }
    }
    return out;
  }();
  return *cells;
}

std::optional<PaperDetectionRow> FindPaperDetectionRow(absl::string_view config) {
  for (const PaperDetectionRow& row : PaperTableI()) {
    if (row.config == config) return row;
  }
  return std::nullopt;
}

std::optional<PaperTrackingCell> FindPaperTrackingCell(absl::string_view detector, absl::string_view association,
                                                      absl::string_view scenario) {
  for (const PaperTrackingCell& cell : PaperTableIII()) {
    if (cell.detector == detector && cell.association == association && cell.scenario == scenario) return cell;
  }
  return std::nullopt;
}

namespace {

absl::StatusOr<std::vector<NamedDetector>> Presets(const std::vector<std::string>& names) {
  std::vector<NamedDetector> out;
  for (const std::string& name : names) {
    UAVTRACK_ASSIGN_OR_RETURN(v1::DetectorConfig config, config::DetectorPreset(name));
    out.push_back({name, std::move(config)});
  }
  return out;
}

}  // namespace

absl::StatusOr<std::vector<NamedDetector>> TableIDetectors() {
  return Presets({"O", "A", "B", "C", "D", "S1", "S4", "MR"});
}

absl::StatusOr<std::vector<NamedDetector>> MinPtsSweepDetectors() {
  std::vector<NamedDetector> out;
  for (int min_pts = 1; min_pts <= 4; ++min_pts) {
    for (const bool layer3 : {true, false}) {
      UAVTRACK_ASSIGN_OR_RETURN(v1::DetectorConfig config, config::DetectorPreset("MR"));
      config.mutable_clustering()->set_min_pts(min_pts);
      config.mutable_consistency()->set_enabled(layer3);
      out.push_back({absl::StrCat("MR min_pts ", min_pts, " L3 ", layer3 ? "on" : "off"), std::move(config)});
    }
  }
  return out;
}

absl::StatusOr<std::vector<NamedDetector>> TableIIIDetectors() { return Presets({"A_s", "B_s", "C_s"}); }

}  // namespace uavtrack::experiment
