#include "fcgrasp/cone_closure_test.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "fcgrasp/lp_closure_test.h"
#include "fcgrasp/tolerances.h"

namespace fcgrasp {

ConeClosureTest::ConeClosureTest(const WrenchMatrix& w) {
  const int k = static_cast<int>(w.cols());
  if (k < 6 || !w.allFinite()) return;
  Eigen::FullPivLU<WrenchMatrix> rank_lu(w);
  if (rank_lu.rank() < 6) return;
  full_rank_ = true;
  first_ = w;
  const double scale = w.colwise().norm().maxCoeff();
  const double tolerance = kConeFacetTolerance * scale;

  // Every 5-subset of the generators: if its hyperplane through the origin leaves all
  // generators on one side, it is a facet of cone(W).
  int idx[5] = {0, 1, 2, 3, 4};
  Eigen::Matrix<double, 5, 6> a;
  for (;;) {
    for (int r = 0; r < 5; ++r) a.row(r) = w.col(idx[r]).transpose();
    const Eigen::FullPivLU<Eigen::Matrix<double, 5, 6>> lu(a);
    if (lu.rank() == 5) {
      Wrench h = lu.kernel().col(0).normalized();
      const Eigen::RowVectorXd side = h.transpose() * w;
      const bool below = side.minCoeff() >= -tolerance;
      const bool above = side.maxCoeff() <= tolerance;
      if (below != above) {  // both would mean every generator on the hyperplane: rank < 6
        if (above) h = -h;
        bool repeated = false;
        for (const Wrench& f : facets_) repeated = repeated || f.dot(h) > 1.0 - 1e-12;
        if (!repeated) facets_.push_back(h);
      }
    }
    // Next 5-subset in lexicographic order.
    int i = 4;
    while (i >= 0 && idx[i] == k - 5 + i) --i;
    if (i < 0) break;
    ++idx[i];
    for (int j = i + 1; j < 5; ++j) idx[j] = idx[j - 1] + 1;
  }
  normals_.resize(6, facets_.size());
  for (size_t f = 0; f < facets_.size(); ++f) normals_.col(f) = facets_[f];
}

ConeTestResult ConeClosureTest::TestForce(const Wrench& gamma) const {
  ConeTestResult r;
  if (!full_rank_) return r;
  const double norm = gamma.norm();
  if (!(norm > 0.0)) return r;
  if (facets_.empty()) {  // cone(W) = R^6: any wrench completes (the first contacts close)
    r.force_closure = true;
    r.margin = 1.0;
    return r;
  }
  // -gamma strictly inside every facet: h . (-gamma) > margin.
  r.margin = (-(normals_.transpose() * gamma)).minCoeff() / norm;
  r.force_closure = r.margin > kConeAcceptMargin;
  return r;
}

ConeTestResult ConeClosureTest::TestCone(const WrenchMatrix& edges) const {
  ConeTestResult r;
  const int m = static_cast<int>(edges.cols());
  if (!full_rank_ || m == 0) return r;
  // Cheap sufficient checks first: an edge, or the cone's axis (the mean of the edges), whose
  // -wrench is inside cone(W). Most accepted cones are accepted here.
  Wrench mean = Wrench::Zero();
  for (int j = 0; j < m; ++j) {
    const ConeTestResult e = TestForce(edges.col(j));
    if (e.force_closure && e.margin > r.margin) r = e;
    mean += edges.col(j) / m;
  }
  const ConeTestResult axis = TestForce(mean);
  if (axis.force_closure && axis.margin > r.margin) r = axis;
  if (r.force_closure) return r;
  // Otherwise the complete answer: W and the edges together positively span R^6 (cone(W) is not
  // all of R^6 here, so this holds exactly when some force of the cone completes W).
  WrenchMatrix all(6, first_.cols() + m);
  all << first_, edges;
  const ClosureVerdict lp = LpClosureTest(all, true);
  r.force_closure = lp.force_closure;
  r.margin = lp.force_closure ? lp.margin : 0.0;
  return r;
}

}  // namespace fcgrasp
