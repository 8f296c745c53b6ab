#include "fcgrasp/wrench_basis.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <random>

#include "fcgrasp/builtin_objects.h"
#include "test_utilities/closure_oracle.h"

namespace fcgrasp {
namespace {

// Six vertices of a regular 6-simplex whose seventh vertex is the origin (edges sqrt(2)):
// e_i - e_7 in R^7, written in an orthonormal basis of the hyperplane orthogonal to (1,..,1).
Matrix6d RegularSimplex() {
  Eigen::Matrix<double, 7, 7> a = Eigen::Matrix<double, 7, 7>::Identity();
  a.col(0).setOnes();
  const Eigen::Matrix<double, 7, 7> q = a.householderQr().householderQ();
  const Eigen::Matrix<double, 7, 6> u = q.rightCols<6>();
  Matrix6d s;
  for (int i = 0; i < 6; ++i) {
    Eigen::Matrix<double, 7, 1> v = Eigen::Matrix<double, 7, 1>::Zero();
    v(i) = 1.0;
    v(6) = -1.0;
    s.col(i) = u.transpose() * v;
  }
  return s;
}

TEST(HypertetrahedronQualityTest, RegularSimplexScoresOneInAnyPoseAndScale) {
  const Matrix6d s = RegularSimplex();
  EXPECT_NEAR(HypertetrahedronQuality(s), 1.0, 1e-12);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 20; ++trial) {
    Matrix6d r;
    for (int i = 0; i < 36; ++i) r(i) = g(rng);
    const Matrix6d rotation = r.householderQr().householderQ();
    const double scale = std::exp(g(rng));
    EXPECT_NEAR(HypertetrahedronQuality(scale * rotation * s), 1.0, 1e-10);
  }
}

TEST(HypertetrahedronQualityTest, DistortedAndSingularSimplicesScoreLess) {
  Matrix6d s = RegularSimplex();
  s.row(0) *= 1.5;
  const double q = HypertetrahedronQuality(s);
  EXPECT_GT(q, 0.0);
  EXPECT_LT(q, 1.0);
  s.col(5) = s.col(4) + s.col(3);
  EXPECT_NEAR(HypertetrahedronQuality(s), 0.0, 1e-12);
  EXPECT_EQ(HypertetrahedronQuality(Matrix6d::Zero()), 0.0);
}

TEST(Determinant6Test, MatchesEigenOnRandomMatrices) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 500; ++trial) {
    Matrix6d m;
    for (int i = 0; i < 36; ++i) m(i) = g(rng);
    const double expected = m.determinant();
    EXPECT_NEAR(Determinant6(m), expected, 1e-10 * std::max(1.0, std::abs(expected)));
  }
}

int Rank(const WrenchMatrix& w) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(w);
  svd.setThreshold(1e-9);
  return static_cast<int>(svd.rank());
}

// Prop. 6: wrenches of three non-aligned contacts have rank 6, on every object.
TEST(Proposition6Test, ThreeNonAlignedContactsHaveRankSix) {
  std::mt19937_64 rng(5);
  for (const std::string& name : BuiltinObjectNames()) {
    const ObjectModel object = MakeBuiltinObject(name);
    for (int m : {3, 5, 8}) {
      const FrictionCone cone(0.5, m);
      for (int trial = 0; trial < 300; ++trial) {
        const std::vector<int> c = test::RandomContacts(object, 3, rng);
        const Eigen::Vector3d a = object.points().col(c[1]) - object.points().col(c[0]);
        const Eigen::Vector3d b = object.points().col(c[2]) - object.points().col(c[0]);
        if (a.cross(b).norm() < 1e-6 * object.torque_scale() * object.torque_scale()) continue;
        const WrenchMatrix w = test::GraspWrenches(object, c, cone);
        ASSERT_EQ(Rank(w), 6) << name << " m=" << m << " contacts " << c[0] << " " << c[1] << " "
                              << c[2];
        EXPECT_GT(FindBestBasis(w, m).quality, 0.0);
      }
    }
  }
}

// Prop. 4: lines that all meet one line have rank 5, so aligned contacts give no basis.
TEST(Proposition6Test, AlignedContactsHaveNoBasis) {
  Eigen::Matrix3Xd p(3, 3), n(3, 3);
  p << 0, 0.5, 1,  //
      0, 0, 0,     //
      0, 0, 0;
  n << 0, 0, 0,  //
      1, 0, -1,  //
      0, 1, 0;
  const ObjectModel object(p, n);
  const WrenchMatrix w = test::GraspWrenches(object, {0, 1, 2}, FrictionCone(0.5, 3));
  EXPECT_EQ(Rank(w), 5);
  EXPECT_LT(FindBestBasis(w, 3).quality, 1e-12);
}

// For m = 3 and three contacts the selection is all 84 six-subsets: it must find the same best
// quality as brute force over all of them.
TEST(FindBestBasisTest, ScoresAll84SubsetsForThreeContactsAndFindsTheBest) {
  const ObjectModel sphere = MakeSphere();
  const FrictionCone cone(0.5, 3);
  std::mt19937_64 rng(9);
  for (int trial = 0; trial < 200; ++trial) {
    const WrenchMatrix w = test::GraspWrenches(sphere, test::RandomContacts(sphere, 3, rng), cone);
    const WrenchBasis best = FindBestBasis(w, 3);
    EXPECT_EQ(best.subsets_scored, 84);
    double brute = 0.0;
    int count = 0;
    for (unsigned mask = 0; mask < 512; ++mask) {
      if (__builtin_popcount(mask) != 6) continue;
      ++count;
      Matrix6d m;
      int k = 0;
      for (int bit = 0; bit < 9; ++bit)
        if (mask >> bit & 1u) m.col(k++) = w.col(bit);
      brute = std::max(brute, HypertetrahedronQuality(m));
    }
    ASSERT_EQ(count, 84);
    EXPECT_NEAR(best.quality, brute, 1e-12);
    // The reported columns are the basis vectors and give the reported quality.
    Matrix6d again;
    for (int i = 0; i < 6; ++i) again.col(i) = w.col(best.columns[i]);
    EXPECT_EQ(again, best.vectors);
    EXPECT_NEAR(HypertetrahedronQuality(again), best.quality, 1e-12);
  }
}

// Prop. 3: a basis never takes more than 3 wrenches of one contact, for any m and n.
TEST(FindBestBasisTest, TakesAtMostThreeWrenchesPerContactForManyEdgesAndFingers) {
  const ObjectModel box = MakeBox();
  std::mt19937_64 rng(13);
  for (int m : {4, 8, 12}) {
    const FrictionCone cone(0.5, m);
    for (int contacts : {3, 4, 6}) {
      for (int trial = 0; trial < 10; ++trial) {
        const WrenchMatrix w =
            test::GraspWrenches(box, test::RandomContacts(box, contacts, rng), cone);
        const WrenchBasis best = FindBestBasis(w, m);
        const int triples = contacts * (contacts - 1) * (contacts - 2) / 6;
        EXPECT_EQ(best.subsets_scored, 84 * triples);
        std::vector<int> per_contact(contacts, 0);
        for (int c : best.columns) ASSERT_LE(++per_contact[c / m], 3);
        EXPECT_GE(best.quality, 0.0);
      }
    }
  }
}

TEST(FindBestBasisTest, ManyContactsStayCheap) {
  const ObjectModel sphere = MakeSphere();
  std::mt19937_64 rng(17);
  const WrenchMatrix w =
      test::GraspWrenches(sphere, test::RandomContacts(sphere, 40, rng), FrictionCone(0.5, 3));
  const WrenchBasis best = FindBestBasis(w, 3);
  EXPECT_EQ(best.subsets_scored, 84 * 120);  // C(kMaxBasisContacts, 3) triples
  EXPECT_GT(best.quality, 0.0);
  for (int c : best.columns) EXPECT_LT(c / 3, kMaxBasisContacts);
}

TEST(FindBestBasisTest, OverflowingWrenchesGiveNoBasisRatherThanNaN) {
  const ObjectModel sphere = MakeSphere();
  WrenchMatrix w = test::GraspWrenches(sphere, {1, 300, 600}, FrictionCone(0.5, 3));
  w *= 1e200;
  const WrenchBasis best = FindBestBasis(w, 3);
  EXPECT_TRUE(std::isfinite(best.quality));
  EXPECT_EQ(best.quality, 0.0);
}

TEST(FindBestBasisTest, RejectsMalformedInput) {
  EXPECT_THROW(FindBestBasis(WrenchMatrix::Zero(6, 9), 2), std::invalid_argument);
  EXPECT_THROW(FindBestBasis(WrenchMatrix::Zero(6, 6), 3), std::invalid_argument);
  EXPECT_THROW(FindBestBasis(WrenchMatrix::Zero(6, 10), 3), std::invalid_argument);
}

}  // namespace
}  // namespace fcgrasp
