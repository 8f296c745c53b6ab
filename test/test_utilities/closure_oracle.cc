#include "test_utilities/closure_oracle.h"

#include "fcgrasp/exact_checker.h"

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>

namespace fcgrasp::test {

double NnlsResidual(const Eigen::MatrixXd& a, const Eigen::VectorXd& b) {
  const Eigen::Index n = a.cols();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<bool> passive(n, false);
  const double tol = 1e-12 * std::max(1.0, a.cwiseAbs().maxCoeff());
  for (int outer = 0; outer < 10 * n + 10; ++outer) {
    const Eigen::VectorXd grad = a.transpose() * (b - a * x);
    Eigen::Index best = -1;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (!passive[j] && grad(j) > tol && (best < 0 || grad(j) > grad(best))) best = j;
    }
    if (best < 0) break;
    passive[best] = true;
    for (int inner = 0; inner < 10 * n + 10; ++inner) {
      std::vector<Eigen::Index> p;
      for (Eigen::Index j = 0; j < n; ++j)
        if (passive[j]) p.push_back(j);
      Eigen::MatrixXd ap(a.rows(), p.size());
      for (size_t k = 0; k < p.size(); ++k) ap.col(k) = a.col(p[k]);
      const Eigen::VectorXd zp = ap.colPivHouseholderQr().solve(b);
      Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
      for (size_t k = 0; k < p.size(); ++k) z(p[k]) = zp(k);
      bool positive = true;
      for (Eigen::Index j : p) positive = positive && z(j) > 0.0;
      if (positive) {
        x = z;
        break;
      }
      double step = 1.0;
      for (Eigen::Index j : p) {
        if (z(j) <= 0.0) step = std::min(step, x(j) / (x(j) - z(j)));
      }
      x += step * (z - x);
      for (Eigen::Index j : p) {
        if (x(j) <= 1e-15) {
          x(j) = 0.0;
          passive[j] = false;
        }
      }
    }
  }
  return (a * x - b).norm();
}

namespace {

int FirstUnreached(const WrenchMatrix& w, double tolerance) {
  if (w.cols() == 0 || !w.allFinite()) return 0;
  for (int k = 0; k < 12; ++k) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(6);
    d(k / 2) = (k % 2) ? -1.0 : 1.0;
    if (NnlsResidual(w, d) > tolerance) return k;
  }
  return -1;
}

}  // namespace

bool OraclePositivelySpans(const WrenchMatrix& w, double tolerance) {
  return FirstUnreached(w, tolerance) < 0;
}

::testing::AssertionResult PositivelySpans(const WrenchMatrix& w, double tolerance) {
  const int k = FirstUnreached(w, tolerance);
  if (k < 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "direction " << ((k % 2) ? "-" : "+") << "e" << k / 2
         << " is not a non-negative combination of the " << w.cols() << " wrenches";
}

WrenchMatrix GraspWrenches(const ObjectModel& object, const std::vector<int>& contacts,
                           const FrictionCone& cone) {
  const int m = cone.edges();
  WrenchMatrix w(6, contacts.size() * m);
  for (size_t i = 0; i < contacts.size(); ++i) {
    const Eigen::Matrix3Xd edges = cone.Edges(object.normals().col(contacts[i]));
    for (int j = 0; j < m; ++j) w.col(i * m + j) = object.WrenchAt(contacts[i], edges.col(j));
  }
  return w;
}

std::vector<int> RandomContacts(const ObjectModel& object, int count, std::mt19937_64& rng) {
  std::vector<int> out;
  std::uniform_int_distribution<int> pick(0, object.size() - 1);
  while (static_cast<int>(out.size()) < count) {
    const int i = pick(rng);
    if (std::find(out.begin(), out.end(), i) == out.end()) out.push_back(i);
  }
  return out;
}

WrenchMatrix CrossPolytope(double s) {
  WrenchMatrix w(6, 12);
  for (int k = 0; k < 6; ++k) {
    w.col(2 * k) = s * Wrench::Unit(k);
    w.col(2 * k + 1) = -s * Wrench::Unit(k);
  }
  return w;
}

Eigen::Matrix3d RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
}

ObjectModel TetrahedronContactsOnSphere(double radius) {
  Eigen::Matrix3Xd n(3, 4);
  n << 1, 1, -1, -1,  //
      1, -1, 1, -1,   //
      1, -1, -1, 1;
  n /= std::sqrt(3.0);
  ObjectModelOptions o;
  o.torque_reference = Eigen::Vector3d::Zero();
  o.torque_scale = radius;
  return ObjectModel(radius * n, n, o);
}

::testing::AssertionResult ExactlyForceClosure(const WrenchMatrix& w) {
  ExactCheckOptions options;
  options.compute_epsilon = false;  // the verdict; epsilon would cost a full hull
  const ExactCheckResult r = ExactClosureChecker(options).Check(w);
  if (r.force_closure) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "the exact checker says not force closure (rank " << r.rank
                                       << (r.degeneracy.empty() ? "" : ", " + r.degeneracy) << ")";
}

}  // namespace fcgrasp::test
