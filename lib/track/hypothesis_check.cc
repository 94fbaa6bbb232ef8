#include "lib/track/hypothesis_check.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"

namespace uavtrack::track {

namespace {

// Tracks in range and in one pair at most, a probability, detections in
// range, ascending, each with a finite log likelihood.
absl::Status CheckUnresolvedPairs(const HypothesisTable& table) {
  std::vector<char> paired(std::max(table.tracks, 0), 0);
  for (size_t k = 0; k < table.unresolved.size(); ++k) {
    const UnresolvedPair& u = table.unresolved[k];
    const bool tracks_ok = u.track_a >= 0 && u.track_a < u.track_b && u.track_b < table.tracks &&
                           !paired[u.track_a] && !paired[u.track_b];
    bool detections_ok = u.detections.size() == u.log_likelihoods.size() && u.half_separation.allFinite();
    for (size_t i = 0; detections_ok && i < u.detections.size(); ++i) {
      detections_ok = u.detections[i] >= 0 && u.detections[i] < table.detections &&
                      (i == 0 || u.detections[i] > u.detections[i - 1]) && std::isfinite(u.log_likelihoods[i]);
    }
    if (!tracks_ok || !detections_ok || !(u.probability >= 0.0 && u.probability <= 1.0)) {
      return absl::InvalidArgumentError(absl::StrCat("hypothesis table: unresolved pair ", k, " (tracks ",
                                                     u.track_a, ", ", u.track_b, ") is malformed"));
    }
    paired[u.track_a] = paired[u.track_b] = 1;
  }
  return absl::OkStatus();
}

}  // namespace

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
  return CheckUnresolvedPairs(table);
}

}  // namespace uavtrack::track
