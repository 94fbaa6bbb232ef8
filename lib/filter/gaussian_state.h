// The Gaussian state of one constant-velocity model: mean [p; v] in the
// global frame G and its covariance (paper Sec. III-C1).
#ifndef UAVTRACK_FILTER_GAUSSIAN_STATE_H_
#define UAVTRACK_FILTER_GAUSSIAN_STATE_H_

#include <Eigen/Core>

namespace uavtrack::filter {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct GaussianState {
  Vector6d mean = Vector6d::Zero();  // [p; v], metres and metres per second
  Matrix6d covariance = Matrix6d::Identity();
};

}  // namespace uavtrack::filter

#endif  // UAVTRACK_FILTER_GAUSSIAN_STATE_H_
