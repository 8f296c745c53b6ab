// What the frontend bench's ideal estimator can reach: where the faces' roughness spreads
// usable and unusable errors over one region, covering 95% must leave out the usable ones there.
#include "bench/ideal_bounds.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace fcgrasp::bench {
namespace {

// 40 x 40 points 2 mm apart: x < 0 is smooth (no roughness), x >= 0 is rough. Every estimate errs
// by 2 degrees against the resolved normal; the true error adds the point's roughness.
struct Surface {
  Eigen::Matrix3Xd points{3, 1600};
  std::vector<double> resolved_error, error, roughness;
  // A rough point's roughness is `low` or `high` degrees, a coin toss (a pattern would let its
  // neighbours' mean tell the two apart).
  Surface(double low, double high) {
    std::mt19937 random(7);
    std::bernoulli_distribution toss(0.5);
    for (int i = 0; i < 40; ++i) {
      for (int j = 0; j < 40; ++j) {
        const int k = 40 * i + j;
        points.col(k) << 0.002 * (i - 20), 0.002 * j, 0.0;
        const double r = i < 20 ? 0.0 : (toss(random) ? high : low);
        roughness.push_back(r);
        resolved_error.push_back(2.0);
        error.push_back(2.0 + r);
      }
    }
  }
};

// The ideal estimator on `s`, points usable below 20 degrees.
IdealBounds Ideal(const Surface& s) {
  return IdealEstimatorBounds(s.points, s.resolved_error, s.error, s.roughness, 20.0);
}

TEST(IdealBounds, RoughnessBelowTheFrictionAngleIsCoveredWithoutExclusions) {
  const Surface s(5.0, 15.0);
  const IdealBounds ideal = Ideal(s);
  EXPECT_GE(ideal.coverage, 0.95);
  EXPECT_EQ(ideal.false_exclusions, 0.0);
}

TEST(IdealBounds, CoveringRoughnessPastTheFrictionAngleLeavesOutTheUsablePointsBesideIt) {
  // Half the rough region, about 400 points, errs by 27 degrees, past the usable 20. 95% coverage
  // leaves at most 80 of the 1,600 points uncovered, so at least 320 of the 27-degree points are
  // covered and left out, and with them the 7-degree points of their cells, which nothing tells
  // apart: per group of 80, the 7-degree half of 8 of the 10 rough groups, 20% of the points;
  // per cell of 16, the cells the coin tosses gave the fewest 27-degree points are left
  // uncovered and spare a few more, but not half of them.
  const Surface s(5.0, 25.0);
  const IdealBounds ideal = Ideal(s);
  EXPECT_GE(ideal.coverage, 0.95);
  EXPECT_GE(ideal.false_exclusions, 0.10);
  EXPECT_LE(ideal.false_exclusions, 0.20 + 1e-9);
}

TEST(IdealBounds, AnErrorTheEstimatorKnowsSetsItsOwnAllowance) {
  // The same, but the 27-degree points' estimates err by 6 degrees against the resolved normal
  // and the others' by 2: the cells of like own error keep them apart, and the 7-degree points
  // keep small bounds.
  Surface s(5.0, 25.0);
  for (size_t j = 0; j < s.error.size(); ++j) {
    if (s.roughness[j] > 20) {
      s.resolved_error[j] = 6.0;
      s.error[j] = 6.0 + s.roughness[j];
    }
  }
  const IdealBounds ideal = Ideal(s);
  EXPECT_GE(ideal.coverage, 0.95);
  EXPECT_LE(ideal.false_exclusions, 0.02);
}

TEST(IdealBounds, TooFewPointsGiveNoFigures) {
  const Surface s(5.0, 15.0);
  const std::vector<double> two(10, 2.0), none(10, 0.0);
  const IdealBounds ideal = IdealEstimatorBounds(s.points.leftCols(10), two, two, none, 20.0);
  EXPECT_EQ(ideal.coverage, 0.0);
}

TEST(IdealBounds, AWallThinnerThanTheNoiseCostsAnyEstimatorHalfThePointsItLeavesOut) {
  // Every point has its other side at 0: each is on its side with probability 1/2, so covering
  // 95% leaves out 90% of the points, half of them rightly oriented (and 80% of those usable).
  EXPECT_NEAR(OrientationFalseExclusionFloor(std::vector<double>(1000, 0.0), 0.001, 0.95, 0.8),
              0.9 * 0.5 * 0.8, 1e-9);
  // Sheets 10 noise widths apart are told apart (Phi(5)): nothing need be left out.
  EXPECT_NEAR(OrientationFalseExclusionFloor(std::vector<double>(1000, 0.01), 0.001, 0.95, 1.0),
              0.0, 1e-9);
}

}  // namespace
}  // namespace fcgrasp::bench
