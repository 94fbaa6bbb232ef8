#include "lib/track/imm_parameters.h"

namespace uavtrack::track {

filter::ImmParameters ImmParametersFromConfig(const v1::TrackerConfig& config) {
  const v1::MotionConfig& m = config.motion();
  filter::ImmParameters p;
  p.q = {m.q_low(), m.q_med(), m.q_high()};
  if (m.transition_size() == 9) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) p.transition(i, j) = m.transition(3 * i + j);
    }
  } else {
    const double stay = m.model_stay_probability();
    p.transition.setConstant((1.0 - stay) / 2.0);
    p.transition.diagonal().setConstant(stay);
  }
  p.measurement_noise = Eigen::Matrix3d::Identity() * (m.measurement_sigma() * m.measurement_sigma());
  return p;
}

Eigen::Vector3d InitialModelProbabilities(const v1::TrackerConfig& config) {
  const auto& values = config.motion().initial_model_probabilities();
  if (values.size() == 3) return Eigen::Vector3d(values[0], values[1], values[2]);
  return Eigen::Vector3d::Constant(1.0 / 3.0);
}

}  // namespace uavtrack::track
