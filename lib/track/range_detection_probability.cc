#include "lib/track/range_detection_probability.h"

#include <algorithm>
#include <cmath>

namespace uavtrack::track {

RangeDetectionProbability::RangeDetectionProbability(const v1::JipdaConfig& config)
    : config_(config), mu_(-std::log1p(-config.prior_detection_probability())) {
  const int bins = std::max(1, static_cast<int>(std::ceil(config.max_range() / config.range_bin())));
  opportunities_.assign(bins, 0.0);
  detections_.assign(bins, 0.0);
}

int RangeDetectionProbability::Bin(double range_m) const {
  const int bin = static_cast<int>(std::max(0.0, range_m) / config_.range_bin());
  return std::min(bin, bins() - 1);
}

double RangeDetectionProbability::Clamp(double p) const {
  return std::clamp(p, config_.min_detection_probability(), config_.max_detection_probability());
}

double RangeDetectionProbability::Prior(double range_m) const {
  // The bin's centre, so that the prior and the counts describe one range;
  // inside the first metre the ratio is held at (r_ref / 1 m)^2.
  const double centre = std::max(1.0, (Bin(range_m) + 0.5) * config_.range_bin());
  const double ratio = config_.reference_range() / centre;
  return Clamp(-std::expm1(-mu_ * ratio * ratio));
}

double RangeDetectionProbability::At(double range_m) const {
  const int bin = Bin(range_m);
  const double w = config_.prior_weight();
  return Clamp((detections_[bin] + w * Prior(range_m)) / (opportunities_[bin] + w));
}

void RangeDetectionProbability::Observe(double range_m, double visible, double detected) {
  const int bin = Bin(range_m);
  opportunities_[bin] += std::clamp(visible, 0.0, 1.0);
  detections_[bin] += std::clamp(detected, 0.0, 1.0);
  const double memory = config_.detection_memory_steps();
  if (opportunities_[bin] > memory) {
    const double scale = memory / opportunities_[bin];
    opportunities_[bin] *= scale;
    detections_[bin] *= scale;
  }
}

}  // namespace uavtrack::track
