// Helpers shared by the filter tests: Gaussian sampling, independent
// textbook reference formulas, NEES and chi-square interval bounds. Kept
// deliberately plain so that they check the library rather than repeat it.
#ifndef UAVTRACK_TESTS_FILTER_FILTER_TEST_UTIL_H_
#define UAVTRACK_TESTS_FILTER_FILTER_TEST_UTIL_H_

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>

#include "lib/filter/gaussian_state.h"

namespace uavtrack::filter::filter_testing {

// 0.975 quantile of the standard normal distribution.
inline constexpr double kNormalQuantile975 = 1.959963984540054;

// Wilson-Hilferty approximation of the chi-square quantile with `dof`
// degrees of freedom at the standard-normal quantile `z`: the cube root of
// chi2/dof is close to normal. Its relative error is below 1e-3 for
// dof >= 100 (checked against tabulated values in kalman_test.cc), far
// finer than the Monte-Carlo effects the NEES tests look at.
inline double ChiSquareQuantile(double z, double dof) {
  const double c = 2.0 / (9.0 * dof);
  const double root = 1.0 - c + z * std::sqrt(c);
  return dof * root * root * root;
}

// The two-sided 95 % interval of a chi2(dof) variable divided by `samples`:
// the interval of an average of `samples` NEES values when their sum is
// chi2(dof).
struct Interval {
  double low = 0.0;
  double high = 0.0;
  bool Contains(double x) const { return x >= low && x <= high; }
};
inline Interval AverageNeesInterval(double dof, double samples) {
  return {ChiSquareQuantile(-kNormalQuantile975, dof) / samples,
          ChiSquareQuantile(kNormalQuantile975, dof) / samples};
}

// Standard error of the mean of `values`, from their own scatter: for
// per-run averages, which are independent across runs even when the samples
// within a run are not.
inline double StandardErrorOfMean(const std::vector<double>& values) {
  const double n = static_cast<double>(values.size());
  double mean = 0.0;
  for (const double v : values) mean += v / n;
  double var = 0.0;
  for (const double v : values) var += (v - mean) * (v - mean) / (n - 1.0);
  return std::sqrt(var / n);
}

template <int N>
Eigen::Matrix<double, N, 1> StandardNormal(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Matrix<double, N, 1> x;
  for (int i = 0; i < N; ++i) x(i) = normal(rng);
  return x;
}

// A draw from N(mean, covariance), covariance positive definite.
template <int N>
Eigen::Matrix<double, N, 1> SampleGaussian(const Eigen::Matrix<double, N, 1>& mean,
                                           const Eigen::Matrix<double, N, N>& covariance,
                                           std::mt19937_64& rng) {
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(covariance);
  return mean + llt.matrixL() * StandardNormal<N>(rng);
}

// Normalised estimation error squared, e^T P^-1 e.
inline double Nees(const Vector6d& truth, const GaussianState& estimate) {
  const Vector6d e = truth - estimate.mean;
  return e.dot(estimate.covariance.ldlt().solve(e));
}

// The textbook Kalman update with an explicit inverse and the short
// covariance form P - K H P: a reference independent of the library's
// Joseph form, equal to it for well-conditioned cases.
inline GaussianState TextbookKalmanUpdate(const GaussianState& predicted,
                                          const Eigen::Vector3d& z, const Eigen::Matrix3d& r) {
  Eigen::Matrix<double, 3, 6> h = Eigen::Matrix<double, 3, 6>::Zero();
  h(0, 0) = h(1, 1) = h(2, 2) = 1.0;
  const Eigen::Matrix3d s = h * predicted.covariance * h.transpose() + r;
  const Eigen::Matrix<double, 6, 3> k = predicted.covariance * h.transpose() * s.inverse();
  GaussianState out;
  out.mean = predicted.mean + k * (z - h * predicted.mean);
  out.covariance = predicted.covariance - k * h * predicted.covariance;
  return out;
}

// N(z; mean, s) from the density formula, in the linear domain.
inline double GaussianDensity(const Eigen::Vector3d& z, const Eigen::Vector3d& mean,
                              const Eigen::Matrix3d& s) {
  const Eigen::Vector3d y = z - mean;
  const double two_pi = 2.0 * 3.14159265358979323846;
  return std::exp(-0.5 * y.dot(s.inverse() * y)) /
         std::sqrt(two_pi * two_pi * two_pi * s.determinant());
}

// A random well-conditioned covariance: A A^T + floor I.
inline Matrix6d RandomCovariance(std::mt19937_64& rng, double scale, double floor) {
  Matrix6d a;
  for (int j = 0; j < 6; ++j) a.col(j) = StandardNormal<6>(rng);
  return scale * a * a.transpose() + floor * Matrix6d::Identity();
}

// The largest absolute entry: the distance the exactness tests bound.
inline double MaxAbs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

}  // namespace uavtrack::filter::filter_testing

#endif  // UAVTRACK_TESTS_FILTER_FILTER_TEST_UTIL_H_
