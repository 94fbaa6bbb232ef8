#include "lib/track/hypothesis_check.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace uavtrack::track {

absl::Status CheckHypothesisTable(const HypothesisTable& table) {
  if (table.tracks < 0 || table.detections < 0 ||
      static_cast<int>(table.gate_probability.size()) != table.tracks) {
    return absl::InvalidArgumentError(absl::StrCat(
        "hypothesis table: ", table.tracks, " tracks, ", table.detections, " detections, ",
        table.gate_probability.size(), " gate probabilities"));
  }
  for (int i = 0; i < table.tracks; ++i) {
    const double pg = table.gate_probability[i];
    if (!(pg > 0.0 && pg <= 1.0)) {
      return absl::InvalidArgumentError(
          absl::StrCat("hypothesis table: gate probability of track ", i, " = ", pg));
    }
  }
  if (!table.existence.empty() || !table.detection_probability.empty() || !table.clutter_density.empty()) {
    if (static_cast<int>(table.existence.size()) != table.tracks ||
        static_cast<int>(table.detection_probability.size()) != table.tracks ||
        static_cast<int>(table.clutter_density.size()) != table.detections) {
      return absl::InvalidArgumentError(absl::StrCat(
          "hypothesis table: ", table.existence.size(), " existence and ", table.detection_probability.size(),
          " detection probabilities for ", table.tracks, " tracks, ", table.clutter_density.size(),
          " clutter densities for ", table.detections, " detections"));
    }
    for (int i = 0; i < table.tracks; ++i) {
      // Existence 1 with P_D P_G near 1 would leave the miss no weight.
      if (!(table.existence[i] >= 0.0 && table.existence[i] < 1.0) ||
          !(table.detection_probability[i] > 0.0 && table.detection_probability[i] < 1.0)) {
        return absl::InvalidArgumentError(absl::StrCat("hypothesis table: track ", i, " has existence ",
                                                       table.existence[i], ", P_D ",
                                                       table.detection_probability[i]));
      }
    }
    for (int j = 0; j < table.detections; ++j) {
      if (!(table.clutter_density[j] > 0.0) || !std::isfinite(table.clutter_density[j])) {
        return absl::InvalidArgumentError(
            absl::StrCat("hypothesis table: clutter density of detection ", j, " = ", table.clutter_density[j]));
      }
    }
  }
  for (size_t k = 0; k < table.gated.size(); ++k) {
    const Hypothesis& h = table.gated[k];
    if (h.track < 0 || h.track >= table.tracks || h.detection < 0 ||
        h.detection >= table.detections) {
      return absl::InvalidArgumentError(absl::StrCat("hypothesis ", k, ": pair (", h.track, ", ",
                                                     h.detection, ") out of range"));
    }
    if (k > 0) {
      const Hypothesis& prev = table.gated[k - 1];
      if (h.track < prev.track || (h.track == prev.track && h.detection <= prev.detection)) {
        return absl::InvalidArgumentError(
            absl::StrCat("hypothesis ", k, ": pairs not ordered by track, then detection"));
      }
    }
    if (!std::isfinite(h.log_likelihood) || !(h.mahalanobis_squared >= 0.0) ||
        !std::isfinite(h.mahalanobis_squared) || !(h.anchor_distance >= 0.0) ||
        !std::isfinite(h.anchor_distance) || !(h.velocity_mismatch >= 0.0) ||
        !std::isfinite(h.velocity_mismatch)) {
      return absl::InvalidArgumentError(absl::StrCat("hypothesis ", k, ": pair (", h.track, ", ",
                                                     h.detection, ") has a non-finite statistic"));
    }
  }
  return absl::OkStatus();
}

}  // namespace uavtrack::track
