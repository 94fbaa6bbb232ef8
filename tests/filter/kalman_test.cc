#include "lib/filter/kalman.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "lib/filter/constant_velocity.h"
#include "tests/filter/filter_test_util.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::filter {
namespace {

using filter_testing::AverageNeesInterval;
using filter_testing::ChiSquareQuantile;
using filter_testing::Interval;
using filter_testing::kNormalQuantile975;
using filter_testing::MaxAbs;
using filter_testing::Nees;
using filter_testing::RandomCovariance;
using filter_testing::SampleGaussian;
using filter_testing::StandardErrorOfMean;
using filter_testing::StandardNormal;
using filter_testing::TextbookKalmanUpdate;
using testing_util::IsOk;
using testing_util::StatusIs;

constexpr double kPi = 3.14159265358979323846;

const Eigen::Matrix3d kR = 0.15 * 0.15 * Eigen::Matrix3d::Identity();

GaussianState SomePredictedState() {
  GaussianState s;
  s.mean << 1.0, -2.0, 3.0, 0.5, 0.0, -0.25;
  std::mt19937_64 rng(7);
  s.covariance = RandomCovariance(rng, 0.05, 0.01);
  return s;
}

// --- prediction ---

TEST(PredictConstantVelocityTest, RejectsNegativeOrNonFiniteInterval) {
  const GaussianState s = SomePredictedState();
  EXPECT_THAT(PredictConstantVelocity(s, -0.1, 1.0),
              StatusIs(absl::StatusCode::kInvalidArgument, "dt"));
  EXPECT_THAT(PredictConstantVelocity(s, std::numeric_limits<double>::quiet_NaN(), 1.0),
              StatusIs(absl::StatusCode::kInvalidArgument, "dt"));
  EXPECT_THAT(PredictConstantVelocity(s, std::numeric_limits<double>::infinity(), 1.0),
              StatusIs(absl::StatusCode::kInvalidArgument, "dt"));
  EXPECT_THAT(PredictConstantVelocity(s, 0.1, -1.0),
              StatusIs(absl::StatusCode::kInvalidArgument, "q"));
}

TEST(PredictConstantVelocityTest, RejectsANonFiniteState) {
  GaussianState s = SomePredictedState();
  s.mean(4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(PredictConstantVelocity(s, 0.1, 1.0),
              StatusIs(absl::StatusCode::kInvalidArgument, "not finite"));
}

TEST(PredictConstantVelocityTest, IsFxAndFPFtPlusQ) {
  const GaussianState s = SomePredictedState();
  const double dt = 0.1;
  const double q = 1.5;
  const absl::StatusOr<GaussianState> p = PredictConstantVelocity(s, dt, q);
  ASSERT_THAT(p, IsOk());
  // Written out without the library's F and Q.
  Vector6d mean = s.mean;
  mean.head<3>() += dt * s.mean.tail<3>();
  Matrix6d f = Matrix6d::Identity();
  for (int i = 0; i < 3; ++i) f(i, i + 3) = dt;
  Matrix6d qm = Matrix6d::Zero();
  for (int i = 0; i < 3; ++i) {
    qm(i, i) = q * q * std::pow(dt, 4) / 4.0;
    qm(i, i + 3) = qm(i + 3, i) = q * q * std::pow(dt, 3) / 2.0;
    qm(i + 3, i + 3) = q * q * dt * dt;
  }
  EXPECT_LE(MaxAbs(p->mean - mean), 1e-15);
  EXPECT_LE(MaxAbs(p->covariance - (f * s.covariance * f.transpose() + qm)), 1e-14);
}

TEST(PredictConstantVelocityTest, ZeroIntervalKeepsTheState) {
  const GaussianState s = SomePredictedState();
  const absl::StatusOr<GaussianState> p = PredictConstantVelocity(s, 0.0, 5.0);
  ASSERT_THAT(p, IsOk());
  EXPECT_EQ(p->mean, s.mean);
  EXPECT_LE(MaxAbs(p->covariance - s.covariance), 1e-15);
}

// --- measurement prediction, distance and likelihood ---

TEST(PredictMeasurementTest, IsHxAndHPHtPlusR) {
  GaussianState s;
  s.mean << 1.0, 2.0, 3.0, 4.0, 5.0, 6.0;
  s.covariance = Matrix6d::Identity();
  s.covariance.topLeftCorner<3, 3>() = Eigen::Vector3d(0.01, 0.02, 0.03).asDiagonal();
  const absl::StatusOr<MeasurementPrediction> m = PredictMeasurement(s, kR);
  ASSERT_THAT(m, IsOk());
  EXPECT_EQ(m->z_hat, Eigen::Vector3d(1.0, 2.0, 3.0));
  const Eigen::Vector3d diag(0.0325, 0.0425, 0.0525);
  EXPECT_LE(MaxAbs(m->innovation_covariance - Eigen::Matrix3d(diag.asDiagonal())), 1e-16);
  EXPECT_LE(MaxAbs(m->inverse - Eigen::Matrix3d(diag.cwiseInverse().asDiagonal())), 1e-12);
  EXPECT_NEAR(m->log_det, std::log(0.0325) + std::log(0.0425) + std::log(0.0525), 1e-13);
}

TEST(PredictMeasurementTest, RejectsANonPositiveDefiniteS) {
  GaussianState s;
  s.covariance = 1e-3 * Matrix6d::Identity();
  EXPECT_THAT(PredictMeasurement(s, -Eigen::Matrix3d::Identity()),
              StatusIs(absl::StatusCode::kInvalidArgument, "positive definite"));
}

TEST(MahalanobisTest, DiagonalHandComputed) {
  MeasurementPrediction m;
  m.z_hat = Eigen::Vector3d(1.0, 1.0, 1.0);
  m.innovation_covariance = Eigen::Vector3d(1.0, 4.0, 9.0).asDiagonal();
  m.inverse = Eigen::Vector3d(1.0, 0.25, 1.0 / 9.0).asDiagonal();
  m.log_det = std::log(36.0);
  const Eigen::Vector3d z(2.0, 3.0, 4.0);  // y = (1, 2, 3): 1 + 1 + 1
  EXPECT_NEAR(MahalanobisSquared(m, z), 3.0, 1e-15);
  EXPECT_NEAR(LogLikelihood(m, z), -0.5 * (3.0 + std::log(36.0) + 3.0 * std::log(2.0 * kPi)),
              1e-14);
}

TEST(MahalanobisTest, CorrelatedHandComputed) {
  // S = [2 1 0; 1 2 0; 0 0 1], |S| = 3, S^-1 = [2 -1 0; -1 2 0; 0 0 3] / 3.
  GaussianState s;
  s.covariance = Matrix6d::Identity();
  s.covariance.topLeftCorner<3, 3>() << 1.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0;
  const absl::StatusOr<MeasurementPrediction> m = PredictMeasurement(s, Eigen::Matrix3d::Identity());
  ASSERT_THAT(m, IsOk());
  EXPECT_NEAR(m->log_det, std::log(3.0), 1e-14);
  // y = (1, 1, 1): (2 - 1 - 1 + 2) / 3 + 1 = 5/3.
  const Eigen::Vector3d z(1.0, 1.0, 1.0);
  EXPECT_NEAR(MahalanobisSquared(*m, z), 5.0 / 3.0, 1e-14);
  EXPECT_NEAR(LogLikelihood(*m, z),
              -0.5 * (5.0 / 3.0 + std::log(3.0) + 3.0 * std::log(2.0 * kPi)), 1e-14);
  // y = (1, -1, 0): (2 + 1 + 1 + 2) / 3 = 2.
  EXPECT_NEAR(MahalanobisSquared(*m, Eigen::Vector3d(1.0, -1.0, 0.0)), 2.0, 1e-14);
}

// --- update ---

TEST(PdaUpdateTest, JosephFormEqualsTheTextbookFormWhenWellConditioned) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    GaussianState predicted;
    predicted.mean = StandardNormal<6>(rng);
    predicted.covariance = RandomCovariance(rng, 0.1, 0.01);
    const Eigen::Vector3d z = predicted.mean.head<3>() + 0.3 * StandardNormal<3>(rng);
    const absl::StatusOr<MeasurementPrediction> m = PredictMeasurement(predicted, kR);
    ASSERT_THAT(m, IsOk());
    const std::vector<WeightedMeasurement> one = {{z, 1.0}};
    const absl::StatusOr<GaussianState> got = PdaUpdate(predicted, *m, kR, one);
    ASSERT_THAT(got, IsOk());
    const GaussianState expected = TextbookKalmanUpdate(predicted, z, kR);
    EXPECT_LE(MaxAbs(got->mean - expected.mean), 1e-10) << trial;
    EXPECT_LE(MaxAbs(got->covariance - expected.covariance), 1e-10) << trial;
  }
}

TEST(PdaUpdateTest, NoMeasurementsReturnsThePrediction) {
  const GaussianState predicted = SomePredictedState();
  const absl::StatusOr<MeasurementPrediction> m = PredictMeasurement(predicted, kR);
  ASSERT_THAT(m, IsOk());
  const absl::StatusOr<GaussianState> none = PdaUpdate(predicted, *m, kR, {});
  ASSERT_THAT(none, IsOk());
  EXPECT_EQ(none->mean, predicted.mean);
  EXPECT_EQ(none->covariance, predicted.covariance);
  const std::vector<WeightedMeasurement> zero_weights = {{Eigen::Vector3d(5.0, 5.0, 5.0), 0.0},
                                                         {Eigen::Vector3d(1.0, 2.0, 3.0), 0.0}};
  const absl::StatusOr<GaussianState> zero = PdaUpdate(predicted, *m, kR, zero_weights);
  ASSERT_THAT(zero, IsOk());
  EXPECT_EQ(zero->mean, predicted.mean);
  EXPECT_EQ(zero->covariance, predicted.covariance);
}

// The PDA posterior is exactly the moment-matched mixture of "no measurement
// is the target's" (the prediction, weight beta_0) and "z_j is"
// (the Kalman update with z_j, weight beta_j).
void ExpectPdaIsMomentMatchedMixture(const std::vector<WeightedMeasurement>& measurements) {
  const GaussianState predicted = SomePredictedState();
  const absl::StatusOr<MeasurementPrediction> m = PredictMeasurement(predicted, kR);
  ASSERT_THAT(m, IsOk());
  const absl::StatusOr<GaussianState> got = PdaUpdate(predicted, *m, kR, measurements);
  ASSERT_THAT(got, IsOk());

  double beta_0 = 1.0;
  std::vector<GaussianState> components = {predicted};
  std::vector<double> weights;
  for (const WeightedMeasurement& wm : measurements) {
    beta_0 -= wm.weight;
    components.push_back(TextbookKalmanUpdate(predicted, wm.z, kR));
    weights.push_back(wm.weight);
  }
  weights.insert(weights.begin(), beta_0);
  Vector6d mean = Vector6d::Zero();
  for (size_t i = 0; i < components.size(); ++i) mean += weights[i] * components[i].mean;
  Matrix6d covariance = Matrix6d::Zero();
  for (size_t i = 0; i < components.size(); ++i) {
    const Vector6d d = components[i].mean - mean;
    covariance += weights[i] * (components[i].covariance + d * d.transpose());
  }
  EXPECT_LE(MaxAbs(got->mean - mean), 1e-10);
  EXPECT_LE(MaxAbs(got->covariance - covariance), 1e-10);
  // A real effect, not a vacuous one: the spread term makes P larger than
  // the weighted sum of the component covariances.
  EXPECT_GT(got->covariance.trace(),
            beta_0 * predicted.covariance.trace() +
                (1.0 - beta_0) * components[1].covariance.trace() + 1e-6);
}

TEST(PdaUpdateTest, EqualsTheMomentMatchedMixtureWithMissProbability) {
  ExpectPdaIsMomentMatchedMixture({{Eigen::Vector3d(1.2, -1.9, 3.1), 0.5},
                                   {Eigen::Vector3d(0.7, -2.3, 2.8), 0.2},
                                   {Eigen::Vector3d(1.4, -1.5, 3.3), 0.1}});
}

TEST(PdaUpdateTest, EqualsTheMomentMatchedMixtureWithoutMissProbability) {
  ExpectPdaIsMomentMatchedMixture(
      {{Eigen::Vector3d(1.2, -1.9, 3.1), 0.6}, {Eigen::Vector3d(0.5, -2.4, 2.6), 0.4}});
}

TEST(PdaUpdateTest, OneMeasurementOfWeightOneIsTheKalmanUpdate) {
  const GaussianState predicted = SomePredictedState();
  const absl::StatusOr<MeasurementPrediction> m = PredictMeasurement(predicted, kR);
  ASSERT_THAT(m, IsOk());
  const Eigen::Vector3d z(1.3, -2.2, 2.9);
  // A zero-weight companion must not change anything.
  const std::vector<WeightedMeasurement> ms = {{z, 1.0}, {Eigen::Vector3d(9.0, 9.0, 9.0), 0.0}};
  const absl::StatusOr<GaussianState> got = PdaUpdate(predicted, *m, kR, ms);
  ASSERT_THAT(got, IsOk());
  const GaussianState expected = TextbookKalmanUpdate(predicted, z, kR);
  EXPECT_LE(MaxAbs(got->mean - expected.mean), 1e-12);
  EXPECT_LE(MaxAbs(got->covariance - expected.covariance), 1e-12);
}

TEST(PdaUpdateTest, RejectsInvalidWeights) {
  const GaussianState predicted = SomePredictedState();
  const absl::StatusOr<MeasurementPrediction> m = PredictMeasurement(predicted, kR);
  ASSERT_THAT(m, IsOk());
  const Eigen::Vector3d z(1.0, -2.0, 3.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const std::vector<WeightedMeasurement>& bad :
       std::vector<std::vector<WeightedMeasurement>>{
           {{z, -0.1}},
           {{z, nan}},
           {{z, inf}},
           {{z, 0.6}, {z, 0.5}},
           {{z, 1.0 + 1e-6}},
           {{Eigen::Vector3d(nan, 0.0, 0.0), 0.5}}}) {
    EXPECT_THAT(PdaUpdate(predicted, *m, kR, bad),
                StatusIs(absl::StatusCode::kInvalidArgument, "measurement"));
  }
  // Rounding above 1 is accepted.
  const std::vector<WeightedMeasurement> rounded = {{z, 0.5}, {z, 0.5 + 1e-12}};
  EXPECT_THAT(PdaUpdate(predicted, *m, kR, rounded), IsOk());
}

TEST(PdaUpdateTest, ResultIsSymmetricPositiveDefiniteForAFarMeasurement) {
  const GaussianState predicted = SomePredictedState();
  const absl::StatusOr<MeasurementPrediction> m = PredictMeasurement(predicted, kR);
  ASSERT_THAT(m, IsOk());
  const std::vector<WeightedMeasurement> ms = {{Eigen::Vector3d(1e6, 0.0, 0.0), 0.5}};
  const absl::StatusOr<GaussianState> got = PdaUpdate(predicted, *m, kR, ms);
  ASSERT_THAT(got, IsOk());
  EXPECT_TRUE(got->mean.allFinite());
  EXPECT_EQ(got->covariance, got->covariance.transpose());
  EXPECT_EQ(Eigen::LLT<Matrix6d>(got->covariance).info(), Eigen::Success);
}

// --- the chi-square bounds used by the consistency tests ---

TEST(ChiSquareQuantileTest, MatchesTabulatedValues) {
  // Exact quantiles (regularised incomplete gamma, computed independently).
  EXPECT_NEAR(ChiSquareQuantile(-kNormalQuantile975, 100), 74.2219, 0.01);
  EXPECT_NEAR(ChiSquareQuantile(kNormalQuantile975, 100), 129.5612, 0.01);
  EXPECT_NEAR(ChiSquareQuantile(-kNormalQuantile975, 300), 253.9123, 0.01);
  EXPECT_NEAR(ChiSquareQuantile(kNormalQuantile975, 300), 349.8745, 0.01);
}

// --- filter consistency (Monte-Carlo NEES) ---

struct NeesRun {
  std::vector<double> per_step_average;  // over the runs, at each step
  double overall_average = 0.0;          // over all runs and steps
  std::vector<double> run_average;       // over the steps of each run
};

// A CV target drawn from the model itself (x_{k+1} = F x_k + G a_k,
// a ~ N(0, q_true^2 I); z = H x + v, v ~ N(0, R)), tracked by a Kalman
// filter assuming q_filter. The filter's prior is the distribution the
// initial truth is drawn from, so with q_filter = q_true the posterior is
// exactly Gaussian and every NEES sample is chi2(6).
NeesRun KalmanNees(double q_true, double q_filter, int runs, int steps, uint64_t seed) {
  const double dt = 0.1;
  std::mt19937_64 rng(seed);
  Matrix6d p0 = Matrix6d::Identity();
  p0.topLeftCorner<3, 3>() *= 0.15 * 0.15;
  const Vector6d x0_mean = (Vector6d() << 5.0, -3.0, 10.0, 1.0, 0.0, -0.5).finished();
  const Matrix6d f = TransitionMatrix(dt);
  Eigen::Matrix<double, 6, 3> g;
  g << 0.5 * dt * dt * Eigen::Matrix3d::Identity(), dt * Eigen::Matrix3d::Identity();

  NeesRun out;
  out.per_step_average.assign(steps, 0.0);
  out.run_average.assign(runs, 0.0);
  for (int run = 0; run < runs; ++run) {
    Vector6d truth = SampleGaussian<6>(x0_mean, p0, rng);
    GaussianState estimate{x0_mean, p0};
    for (int k = 0; k < steps; ++k) {
      if (k > 0) {
        truth = f * truth + g * (q_true * StandardNormal<3>(rng));
        absl::StatusOr<GaussianState> predicted = PredictConstantVelocity(estimate, dt, q_filter);
        EXPECT_THAT(predicted, IsOk());
        estimate = *predicted;
      }
      const Eigen::Vector3d z = truth.head<3>() + 0.15 * StandardNormal<3>(rng);
      const absl::StatusOr<MeasurementPrediction> m = PredictMeasurement(estimate, kR);
      EXPECT_THAT(m, IsOk());
      const std::vector<WeightedMeasurement> one = {{z, 1.0}};
      absl::StatusOr<GaussianState> updated = PdaUpdate(estimate, *m, kR, one);
      EXPECT_THAT(updated, IsOk());
      estimate = *updated;
      const double nees = Nees(truth, estimate);
      out.per_step_average[k] += nees / runs;
      out.overall_average += nees / (static_cast<double>(runs) * steps);
      out.run_average[run] += nees / steps;
    }
  }
  return out;
}

TEST(KalmanConsistencyTest, NeesOfAMatchedFilterIsChiSquare) {
  constexpr int kRuns = 50;
  constexpr int kSteps = 100;
  const NeesRun nees = KalmanNees(/*q_true=*/1.5, /*q_filter=*/1.5, kRuns, kSteps, /*seed=*/2024);

  // Per step: the sum of N independent chi2(6) NEES values is chi2(6N).
  const Interval per_step = AverageNeesInterval(6.0 * kRuns, kRuns);
  int outside = 0;
  double lowest = 1e9;
  double highest = 0.0;
  for (const double a : nees.per_step_average) {
    if (!per_step.Contains(a)) ++outside;
    lowest = std::min(lowest, a);
    highest = std::max(highest, a);
  }
  // Over time: N K samples, treated as independent, sum ~ chi2(6 N K).
  const Interval overall = AverageNeesInterval(6.0 * kRuns * kSteps, kRuns * kSteps);
  std::cout << "[Kalman NEES] " << kRuns << " runs x " << kSteps << " steps, q = 1.5\n"
            << "  per-step average: 95% interval [" << per_step.low << ", " << per_step.high
            << "], " << outside << "/" << kSteps << " steps outside, range [" << lowest << ", "
            << highest << "]\n"
            << "  overall average " << nees.overall_average << ", 95% interval [" << overall.low
            << ", " << overall.high << "] (its iid standard error "
            << std::sqrt(12.0 / (kRuns * kSteps)) << "; from the scatter of the run averages "
            << StandardErrorOfMean(nees.run_average) << ")\n";
  ::testing::Test::RecordProperty("kalman_nees_overall", std::to_string(nees.overall_average));
  ::testing::Test::RecordProperty("kalman_nees_steps_outside", outside);

  // Each per-step average lies in its own 95 % interval with probability
  // 0.95, so about 5 of 100 steps fall outside even for a perfect filter:
  // requiring all 100 inside would reject a correct filter 99 % of the time.
  // The check is therefore on the rate: at most 10 outside (P < 1.1 % for a
  // Binomial(100, 0.05); about 6 % over 200 seeds, as neighbouring steps are
  // correlated).
  EXPECT_LE(outside, 10);
  // The chi-square check of the time average. Caveat: the N K samples are chi2(6) each but
  // correlated in time within a run (the estimation error persists over the
  // filter's time constant), so their sum is not chi2(6 N K): the real
  // scatter of this average is about twice what the interval assumes (the
  // standard errors printed above), and over 200 seeds a correct filter
  // falls outside it about 37 % of the time. It passes for this seed; the
  // check below is the one that stays valid under the correlation.
  EXPECT_TRUE(overall.Contains(nees.overall_average)) << nees.overall_average;
  // Mean NEES 6 within the 95 % confidence interval of the run averages,
  // which are independent (t quantile, 49 degrees of freedom).
  constexpr double kT975 = 2.0096;
  EXPECT_LE(std::abs(nees.overall_average - 6.0), kT975 * StandardErrorOfMean(nees.run_average));
}

TEST(KalmanConsistencyTest, NeesDetectsAnOverconfidentFilter) {
  // The same check must fail when the filter assumes too little process
  // noise: otherwise the test above proves nothing.
  constexpr int kRuns = 50;
  constexpr int kSteps = 100;
  const NeesRun nees = KalmanNees(/*q_true=*/1.5, /*q_filter=*/0.5, kRuns, kSteps, 2024);
  const Interval overall = AverageNeesInterval(6.0 * kRuns * kSteps, kRuns * kSteps);
  std::cout << "[Kalman NEES, q_filter = q_true / 3] overall average " << nees.overall_average
            << " (interval [" << overall.low << ", " << overall.high << "])\n";
  EXPECT_GT(nees.overall_average, overall.high);
  EXPECT_GT(nees.overall_average - 6.0, 2.0096 * StandardErrorOfMean(nees.run_average));
}

}  // namespace
}  // namespace uavtrack::filter
