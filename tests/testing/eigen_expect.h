// A gtest expectation on 3-vectors that prints both when it fails.
#ifndef UAVTRACK_TESTS_TESTING_EIGEN_EXPECT_H_
#define UAVTRACK_TESTS_TESTING_EIGEN_EXPECT_H_

#include <Eigen/Core>

#include "gtest/gtest.h"

namespace uavtrack::testing_util {

// Expects |actual - expected| <= tolerance (Euclidean norm).
inline void ExpectVectorNear(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected,
                             double tolerance = 1e-12) {
  EXPECT_LE((actual - expected).norm(), tolerance)
      << "actual " << actual.transpose() << ", expected " << expected.transpose();
}

}  // namespace uavtrack::testing_util

#endif  // UAVTRACK_TESTS_TESTING_EIGEN_EXPECT_H_
