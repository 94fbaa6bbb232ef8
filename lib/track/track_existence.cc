#include "lib/track/track_existence.h"

#include <algorithm>
#include <cmath>

namespace uavtrack::track {

Existence PredictExistence(const Existence& e, double dt_s, const v1::JipdaConfig& config) {
  const double survival = std::pow(config.survival_per_second(), dt_s);
  const double hide = -std::expm1(-config.hide_rate() * dt_s);
  const double reappear = -std::expm1(-config.reappear_rate() * dt_s);
  Existence out;
  out.visible = survival * (e.visible * (1.0 - hide) + e.hidden * reappear);
  out.hidden = survival * (e.hidden * (1.0 - reappear) + e.visible * hide);
  return out;
}

Existence UpdateExistence(const Existence& predicted, double visible_posterior, double detected, double pd,
                          double pg) {
  const double no_detection = std::clamp(1.0 - visible_posterior * detected, 0.0, 1.0);
  Existence out;
  out.visible = visible_posterior;
  out.hidden = no_detection * predicted.hidden / (1.0 - predicted.visible * pd * pg);
  return out;
}

}  // namespace uavtrack::track
