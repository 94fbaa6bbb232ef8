// The constant-velocity motion model of every IMM sub-model (paper Sec.
// III-C1, eq. 4): x_k = F_k x_{k-1} + w_k with
//   F_k = [I  dt I; 0  I],  Q_k = G_k q^2 I G_k^T,  G_k = [dt^2/2 I; dt I],
// q the model's acceleration noise (m/s^2, one sigma per axis), and the
// position-only measurement z = H x + v, H = [I 0], v ~ N(0, R) (eq. 5).
// (Equation numbers are the paper's LaTeX numbering: eqs. 1-3 are the
// detector's, 4-5 the models, 6-7 mixing, 8 the model probabilities, 9 the
// fusion, 10 the innovation.) The paper prints G with a stray transpose;
// G is 6x3 here, as Q = G q^2 I G^T must be 6x6.
#ifndef UAVTRACK_FILTER_CONSTANT_VELOCITY_H_
#define UAVTRACK_FILTER_CONSTANT_VELOCITY_H_

#include <Eigen/Core>

#include "lib/filter/gaussian_state.h"

namespace uavtrack::filter {

Matrix6d TransitionMatrix(double dt_s);
Matrix6d ProcessNoise(double dt_s, double q);
// H = [I_3 0].
Eigen::Matrix<double, 3, 6> MeasurementMatrix();

}  // namespace uavtrack::filter

#endif  // UAVTRACK_FILTER_CONSTANT_VELOCITY_H_
