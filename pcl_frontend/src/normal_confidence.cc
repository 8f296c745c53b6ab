// How far each estimated normal can be trusted, from the estimator's own neighbourhoods.
//
// A PCA normal errs for two reasons: the noise tilts the fitted plane, and the surface's own
// bending does where the neighbourhood is not centred on the point (at a view's silhouette, a
// hole, a cut), since the plane then takes the normal of the neighbourhood's centroid, not the
// point's. Only the first is unknown. The bending is modelled: a quadric height field
// h = a u^2 + b uv + c v^2 + d u + e v + f over the PCA plane, fitted to the same neighbours by
// least squares (the osculating jet of Cazals & Pouget, CGAL's jet_estimate_normals, at degree
// 2). The bound adds
// - the tilt: the angle between the PCA normal and the quadric's normal at the point, which the
//   data give exactly (both come from the same points, so their noise is shared);
// - the quadric normal's own noise: three standard errors of its gradient at the point, from
//   the fit's covariance sigma^2 (X^T X)^-1 with sigma the fit's own residual (a 2D Gaussian
//   error exceeds 3 sigma with probability exp(-4.5) = 1.1%). Where the point lies at the edge
//   of its neighbourhood, the gradient is an extrapolation and this term grows, as it should;
// - what the quadric leaves of the surface's turning: the rms angle between the neighbours' own
//   normals and the quadric's normal field at their positions. The first two alone covered the
//   true error at only 50-87% of the points of `fcgrasp bench frontend` (the YCB meshes' facets
//   turn by 2-3 degrees from one to the next, below what 1 mm of noise lets any fit resolve);
//   with it, 93-99% on the objects without thin walls (the power drill, whose facets are the
//   roughest, 76%). Most of the term is noise, not turning: on a flat plane with 0.8 mm of
//   noise (100 x 100 mm at 1.5 mm spacing, k = 100, 300 centres; a numpy model of this fit) it
//   is 3.5 degrees (median) where the PCA normal errs by 1.5, from the quadric field's own error
//   towards the neighbourhood's rim (its curvature coefficients' error times the distance) and
//   the neighbours' own noise. There the bound is 4.8 times the median error at 100% coverage;
//   the tilt and three standard errors alone would be 2.6 times at 98.7%, which meets the
//   targets of `fcgrasp bench frontend` on that plane but covers only 50-87% on the YCB meshes.
//   The YCB facets' turning is what this noise-sized term happens to cover.
// Where a quadric does not explain the neighbourhood (a box's edge, two sheets of a thin wall,
// stray points), its residual exceeds the noise (a chi-square test against the object's median
// residual, or in a single view against the depth noise times the cosine of the point's
// incidence: NoiseAlongNormals), or more than a tenth of the neighbours' normals turn away
// from the quadric's field by 20 degrees; the bound is then the conservative one that stood alone before: the plane's
// noise plus the largest angle between the normal and any neighbour's. That bound alone counted
// a smooth surface's own turning as error: it left out 23-80% of the points whose true error
// was below the friction angle (bench frontend), where this one leaves out 6-22%. The bench
// reports per object how often the true error stays within the bound (coverage), the median
// bound over the median true error (tightness) and those false exclusions.
//
// Measured and not taken (bench frontend; coverage / tightness / false exclusions on the seven
// objects without thin walls, then bench singleview):
// - Weighting the terms differently only slides along one frontier. Adding the noise and the
//   turning in quadrature (tilt + sqrt((3 se)^2 + rms^2)) gave tightness 1.2-2.8 but coverage
//   68-98%; 2.45 sqrt(se^2 + rms^2 / 2) + tilt gave 79-99% at 1.8-4.0. The true error's tail is
//   heavier than any scale of these terms: its 95th percentile over sqrt(se^2 + rms^2 / 2) is
//   1.7 on the apple and 3.6 on the cracker box (a Rayleigh error's is 2.45), so no one factor
//   gives both 95% coverage and tightness 3 on both.
// - Dropping the neighbours' turning test (a misfit alone marks what the quadric cannot model):
//   false exclusions 2.3-17%, coverage 0.1-1.8 points lower, but 174 of 180 grasps held against
//   178 (the drill 16 of 20): the points it marks err in a heavy tail.
// - A quadric grown from the 20 nearest over the neighbours within 3 noise of it, for the points
//   left out: false exclusions 1.0-5.4%, 178 of 180 held, single views 88.8% holding against
//   88.1%, but coverage 1.5-3.7 points lower, and the grown sheet held 93-100% of the
//   neighbourhood (median): at the YCB objects' rounded edges it does not separate the faces,
//   it only fits the quadric's normal without the turning test.
// - For the points left out, the largest angle to the neighbours on the point's own side of a
//   two-means split of their normals instead of to all of them: false exclusions fell (the
//   cracker box 23.3 -> 12.2%, the hammer 18.5 -> 15.1%, the banana 12.4 -> 5.3%), but coverage
//   0.4-2.3 points (the drill 76.7 -> 74.4%), 177 of 180 held, and a drill grasp failed even
//   with 32-edge cones: near an edge the neighbours' own normals lean with the point's.
//
// The orientation confidence is the chance that the normal points to its own side, Phi(t / 2
// sigma): t is the distance to the nearest neighbour whose normal points the other way (the
// surface's other side, or a normal flipped by the orientation), sigma the noise. Noise puts a
// point past the mid-plane of a wall of thickness t with probability Phi(-t / 2 sigma), where no
// estimator can tell its side; the same quantity is the bench's ceiling, there with the true
// normals. (A file's normals that the front end re-oriented do not get it: on clean samples of
// the bowl the orientation errs in whole patches, where no neighbour disagrees, and leaving out
// the points it doubts made 9 of 20 grasps hold instead of 18 of 20.)
#include <pcl/memory.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/kdtree/kdtree_flann.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "parallel_for.h"
#include "pcl_cloud.h"
#include "stages.h"

namespace fcgrasp::frontend::internal {
namespace {

// The standard errors of the noise terms.
constexpr double kNoiseSigmas = 3.0;
// Neighbours whose normals make more than 120 degrees with this one point the other way.
constexpr double kOppositeCosine = -0.5;
// Fewest neighbours a quadric (6 coefficients) is fitted to; fewer keep the conservative bound.
constexpr int kMinQuadricPoints = 12;
// The chi-square test of the fit: a residual variance more than this many standard deviations
// (sqrt(2 / dof) of the noise variance) above the noise's is something a quadric cannot model.
constexpr double kMisfitSigmas = 3.0;
// The share of neighbours whose own normals may turn away from the quadric's normal field by
// more than kModelSpread (radians, 20 degrees): more is an edge or a second sheet (a smooth
// patch's neighbours stay within their own noise of it, a few degrees at 1 mm noise).
constexpr double kModelSpreadShare = 0.1;
constexpr double kModelSpread = 20.0 * 3.14159265358979323846 / 180.0;
// The least cosine of incidence that scales a single view's depth noise (NoiseAlongNormals).
constexpr double kMinIncidence = 0.25;


// The quadric of one neighbourhood and what it says of the point's PCA normal.
struct QuadricFit {
  bool ok = false;
  double residual = 0.0;       // rms residual along the normal (input units), dof N - 6
  double dof = 0.0;
  double tilt = 0.0;           // radians between the PCA normal and the quadric's at the point
  double standard_error = 0.0; // radians: the quadric normal's at the point, per the fit
  double model_spread = 0.0;   // share of neighbours whose normals leave the quadric's field
  double model_rms = 0.0;      // rms angle between the neighbours' normals and the field
};

// The quadric h(u, v) over the PCA frame `axes` (columns: normal, middle, largest direction)
// centred at `c`, fitted to the neighbours `nb`; `scale` normalises u, v, h for conditioning.
QuadricFit FitQuadric(const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& normals,
                      const pcl::Indices& nb, int i, const Eigen::Vector3d& c,
                      const Eigen::Matrix3d& axes, double scale) {
  QuadricFit fit;
  const int count = static_cast<int>(nb.size());
  if (count < kMinQuadricPoints || !(scale > 0)) return fit;
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  auto local = [&](const Eigen::Vector3d& x) -> Eigen::Vector3d {
    return axes.transpose() * (x - c) / scale;  // (h, v, u)
  };
  auto features = [](double u, double v) {
    Vector6d f;
    f << u * u, u * v, v * v, u, v, 1.0;
    return f;
  };
  // Each neighbour's local coordinates, once for the three passes below.
  thread_local std::vector<Eigen::Vector3d> locals;
  locals.resize(nb.size());
  for (size_t m = 0; m < nb.size(); ++m) locals[m] = local(points.col(nb[m]));
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
  Vector6d b = Vector6d::Zero();
  for (const Eigen::Vector3d& l : locals) {
    const Vector6d f = features(l(2), l(1));
    a.selfadjointView<Eigen::Lower>().rankUpdate(f);
    b += f * l(0);
  }
  a.triangularView<Eigen::StrictlyUpper>() = a.transpose();
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(a);
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-12)) return fit;
  const Vector6d beta = ldlt.solve(b);
  double rss = 0.0;
  for (const Eigen::Vector3d& l : locals) {
    const double r = l(0) - features(l(2), l(1)).dot(beta);
    rss += r * r;
  }
  fit.dof = count - 6;
  const double variance = rss / fit.dof;  // normalised units
  fit.residual = std::sqrt(variance) * scale;
  // The gradient at (u, v) and its Jacobian in the coefficients.
  auto gradient = [&](double u, double v) {
    return Eigen::Vector2d(2 * beta(0) * u + beta(1) * v + beta(3),
                           beta(1) * u + 2 * beta(2) * v + beta(4));
  };
  auto normal_at = [&](double u, double v) {
    const Eigen::Vector2d g = gradient(u, v);
    return (axes * Eigen::Vector3d(1.0, -g(1), -g(0))).normalized();
  };
  const Eigen::Vector3d lp = local(points.col(i));
  const double up = lp(2), vp = lp(1);
  // The gradient's Jacobian in the coefficients at the point: its covariance is
  // variance J A^-1 J^T.
  Eigen::Matrix<double, 2, 6> jac;
  jac << 2 * up, vp, 0, 1, 0, 0, 0, up, 2 * vp, 0, 1, 0;
  const Eigen::Matrix2d cov = variance * jac * ldlt.solve(jac.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov, Eigen::EigenvaluesOnly);
  fit.standard_error = std::sqrt(std::max(0.0, eig.eigenvalues()(1)));
  const Eigen::Vector3d nq = normal_at(up, vp);
  fit.tilt = std::acos(std::min(1.0, std::abs(nq.dot(normals.col(i)))));
  // The neighbours' normals against the quadric's field at their positions.
  int away = 0;
  double sum2 = 0.0;
  for (size_t m = 0; m < nb.size(); ++m) {
    const Eigen::Vector3d& l = locals[m];
    const double cosine = std::abs(normal_at(l(2), l(1)).dot(normals.col(nb[m])));
    away += cosine < std::cos(kModelSpread) ? 1 : 0;
    const double angle = std::acos(std::min(1.0, cosine));
    sum2 += angle * angle;
  }
  fit.model_rms = std::sqrt(sum2 / count);
  fit.model_spread = static_cast<double>(away) / count;
  fit.ok = std::isfinite(fit.tilt) && std::isfinite(fit.standard_error);
  return fit;
}

// Each query's noise along its normal, which the quadric's residual is tested against: `noise`
// (the given or the median residual) everywhere, or, seen by one depth sensor at `sensor`, the
// depth noise times the cosine of the point's incidence. A depth sensor errs along its rays: a
// surface turned to it scatters by the whole depth noise, one seen at a slant by a fraction of
// it. The depth noise is `given`, or the median over the fitted quadrics of their residual over
// that cosine. One noise for every point made a single view's median residual the limit: on a
// YCB hammer lying on the table, seen from 30 degrees up, the residuals were 1.03 mm times the
// cosine at every incidence, the median 0.53 mm, and 93% of the points turned to the camera
// (cosine above 0.8) took the conservative bound instead of 13%. The cosine is floored at
// kMinIncidence: at grazing incidence mixed pixels, not the depth noise, scatter the points.
std::vector<double> NoiseAlongNormals(const Eigen::Matrix3Xd& points,
                                      const Eigen::Matrix3Xd& normals,
                                      const std::vector<int>& queries,
                                      const std::vector<QuadricFit>& fits, double given,
                                      double noise, const std::optional<Eigen::Vector3d>& sensor) {
  const size_t q = queries.size();
  if (!sensor) return std::vector<double>(q, noise);
  std::vector<double> incidence(q);
  std::vector<double> along_rays;
  for (size_t r = 0; r < q; ++r) {
    const Eigen::Vector3d ray = points.col(queries[r]) - *sensor;
    const double cosine =
        std::abs(normals.col(queries[r]).dot(ray)) / std::max(ray.norm(), 1e-12);
    incidence[r] = std::isfinite(cosine) ? std::max(kMinIncidence, cosine) : 1.0;
    if (fits[r].ok) along_rays.push_back(fits[r].residual / incidence[r]);
  }
  const double depth = given > 0 || along_rays.empty() ? noise : Median(along_rays);
  for (double& c : incidence) c *= depth;
  return incidence;
}

}  // namespace

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

NormalConfidence EstimateNormalConfidence(const Eigen::Matrix3Xd& points,
                                          const Eigen::Matrix3Xd& normals,
                                          const std::vector<int>& queries, int neighbours,
                                          double radius, double noise, int threads,
                                          const Neighbourhoods* searched,
                                          const std::optional<Eigen::Vector3d>& sensor) {
  const int n = static_cast<int>(points.cols());
  const int q = static_cast<int>(queries.size());
  NormalConfidence out;
  out.error = Eigen::VectorXd::Zero(q);
  out.orientation = Eigen::VectorXd::Ones(q);
  if (n < 3 || q == 0) return out;
  const int k = std::min(neighbours, n);
  const bool known = searched && searched->Cover(n, k, radius);
  const Cloud::Ptr cloud = known ? nullptr : ToCloud(points);
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  if (!known) tree.setInputCloud(cloud);

  std::vector<double> plane_error(q), spread(q), opposite(q), nearest(q), plane_residual(q);
  std::vector<QuadricFit> fits(q);
  // Each query's figures are its own: the queries are split between the threads.
  ParallelFor(q, threads, [&](int begin, int end) {
  pcl::Indices nb;
  std::vector<float> d2;
  for (int r = begin; r < end; ++r) {
    const int i = queries[r];
    if (known) {
      const auto first = searched->index.begin() + searched->offset[i];
      nb.assign(first, first + searched->count[i]);
    } else if (radius > 0) {
      tree.radiusSearch((*cloud)[i], radius, nb, d2);
    } else {
      tree.nearestKSearch((*cloud)[i], k, nb, d2);
    }
    const Eigen::Vector3d p = points.col(i);
    const Eigen::Vector3d ni = normals.col(i);
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (auto j : nb) c += points.col(j);
    const double count = static_cast<double>(nb.size());
    c /= std::max(1.0, count);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    double smallest_cosine = 1.0;  // the largest angle is its acos (acos decreases)
    double t = std::numeric_limits<double>::infinity();
    nearest[r] = std::numeric_limits<double>::infinity();
    for (auto j : nb) {
      const Eigen::Vector3d d = points.col(j) - c;
      cov += d * d.transpose();
      if (static_cast<int>(j) == i) continue;
      nearest[r] = std::min(nearest[r], (points.col(j) - p).norm());
      const double cosine = std::clamp(ni.dot(normals.col(j)), -1.0, 1.0);
      smallest_cosine = std::min(smallest_cosine, cosine);
      if (cosine < kOppositeCosine) t = std::min(t, (points.col(j) - p).norm());
    }
    cov /= std::max(1.0, count);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(cov);
    const Eigen::Vector3d l = eig.eigenvalues().cwiseMax(0.0);  // ascending
    // The conservative bound: the plane's noise plus the neighbours' spread.
    const double standard_error =
        l(1) > 0 && count > 3 ? std::sqrt(l(0) / (count * l(1))) : M_PI;
    plane_error[r] = kNoiseSigmas * standard_error;
    plane_residual[r] = std::sqrt(l(0));
    spread[r] = nb.size() > 1 ? std::acos(smallest_cosine) : M_PI;
    opposite[r] = t;
    fits[r] = FitQuadric(points, normals, nb, i, c, eig.eigenvectors(), std::sqrt(l(1) + l(2)));
  }
  });
  // The noise: the quadrics' median residual, which the surface's bending does not inflate as
  // it does a plane's; the planes' where no quadric could be fitted (fewer than
  // kMinQuadricPoints neighbours).
  std::vector<double> residuals;
  for (const QuadricFit& f : fits) {
    if (f.ok) residuals.push_back(f.residual);
  }
  if (residuals.empty()) residuals = plane_residual;
  out.noise = noise > 0 ? noise : Median(residuals);
  const std::vector<double> noise_at = NoiseAlongNormals(points, normals, queries, fits, noise,
                                                         out.noise, sensor);
  // The orientation itself resolves no finer than the points' spacing (OrientOutward's depth
  // test and neighbourhoods): on clean samples of a wall thinner than about two spacings it
  // can err as noise makes it err, so the width used is at least half the median spacing.
  for (double& d : nearest) {
    if (!std::isfinite(d)) d = 0.0;
  }
  const double width = std::max(out.noise, 0.5 * Median(nearest));
  for (int r = 0; r < q; ++r) {
    const QuadricFit& f = fits[r];
    const double limit = noise_at[r] * noise_at[r] *
                         (1.0 + kMisfitSigmas * std::sqrt(2.0 / std::max(1.0, f.dof)));
    const bool modelled =
        f.ok && f.residual * f.residual <= limit && f.model_spread <= kModelSpreadShare;
    // The neighbours' normals vary about the quadric's field by model_rms: partly their own
    // noise and the field's uncertainty away from the point, partly the surface turning below
    // the neighbourhood's scale, which no fit resolves. All of it is added. Its excess over
    // what the noise explains (the neighbours' plane-fit variance and the field's covariance)
    // was measured too: on the YCB meshes, whose facets turn by 2-3 degrees from one to the
    // next, it covered 66-93% of the points, held 177 of 180 grasps in bench frontend and 90%
    // instead of 97.5% of the cracker box's single-view grasps; all of it covers 93-99% (the
    // drill 76%), at the cost of bounds about 4.5 times the typical error on a noisy sphere.
    const double bound = modelled ? f.tilt + kNoiseSigmas * f.standard_error + f.model_rms
                                  : plane_error[r] + spread[r];
    out.error(r) = std::min(M_PI, bound);
    if (std::isfinite(opposite[r])) {
      const double z = width > 0 ? opposite[r] / (2.0 * width)
                                 : std::numeric_limits<double>::infinity();
      out.orientation(r) = 0.5 * std::erfc(-z / std::sqrt(2.0));
    }
  }
  return out;
}

}  // namespace fcgrasp::frontend::internal
