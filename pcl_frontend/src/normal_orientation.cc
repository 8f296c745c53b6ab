// Orientation of normals: outward for a complete object (visibility votes, then propagation),
// and the check of a file's normals against it.
#include <pcl/memory.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/kdtree/kdtree_flann.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <queue>
#include <random>
#include <utility>
#include <vector>

#include "fcgrasp/frontend/point_grid.h"
#include "pcl_cloud.h"
#include "stages.h"

namespace fcgrasp::frontend::internal {
namespace {

// A grid cell index, clamped to the 31 bits the keys hold: a far outlier over a tiny spacing
// would otherwise overflow the conversion (undefined behaviour), and shares the edge cell instead.
std::int64_t Cell(double x) {
  constexpr double kLimit = (1 << 30) - 1;
  return static_cast<std::int64_t>(std::clamp(std::floor(x), -kLimit, kLimit));
}

// The visibility votes' views: kViews orthographic views spread over the sphere (a Fibonacci
// lattice). Views that see a surface at a grazing angle (|n . v| < kMinFacing) say little about
// its side; a point is seen from both sides when its smaller side's votes exceed kBothSides of
// the larger's, and decided when the votes' sum reaches kDecisive.
constexpr int kViews = 64;
constexpr double kMinFacing = 0.2;
constexpr double kBothSides = 0.3;
constexpr double kDecisive = 0.5;

Eigen::Vector3d ViewDirection(int v) {
  const double z = 1.0 - 2.0 * (v + 0.5) / kViews;
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  const double phi = 3.14159265358979323846 * (3.0 - std::sqrt(5.0)) * v;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

// A visible point's vote from a view it faces (`facing` = n . v): for its side or against it.
void Vote(double facing, double* vote, double* against) {
  if (facing >= kMinFacing) {
    *vote += facing;
  } else if (facing <= -kMinFacing) {
    *against += facing;
  }
}

bool SeenFromBothSides(double pos, double neg) {
  return std::min(pos, neg) > kBothSides * std::max(pos, neg);
}

// The k-nearest-neighbour graph joins each point to its kGraph nearest.
constexpr int kGraph = 10;

// A k-d tree over the points (in single precision) and the buffers its searches fill, reused
// from one search to the next.
struct NeighbourSearch {
  Cloud::Ptr cloud;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  pcl::Indices nb;
  std::vector<float> d2;
};

// The k-nearest-neighbour graph, each edge in both directions, and the distance from each point
// to the second result of its search (its nearest other point).
struct NeighbourGraph {
  std::vector<std::vector<int>> adj;
  std::vector<double> spacing;
};

NeighbourGraph BuildNeighbourGraph(NeighbourSearch* search) {
  const Cloud& cloud = *search->cloud;
  const int n = static_cast<int>(cloud.size());
  const int k = std::min(kGraph + 1, n);
  NeighbourGraph graph;
  graph.adj.resize(n);
  pcl::Indices& nb = search->nb;
  std::vector<float>& d2 = search->d2;
  for (int i = 0; i < n; ++i) {
    search->tree.nearestKSearch(cloud[i], k, nb, d2);
    for (size_t m = 0; m < nb.size(); ++m) {
      const int j = static_cast<int>(nb[m]);
      if (j == i) continue;
      graph.adj[i].push_back(j);
      graph.adj[j].push_back(i);
    }
    if (d2.size() > 1) graph.spacing.push_back(std::sqrt(d2[1]));
  }
  return graph;
}

// The point spacing (`gap`) and the image cell of the views.
struct ImageScale {
  double gap;
  double cell;
};

// Image cells of a few point spacings leave no holes in a projected surface (a hole would let
// the sheet behind vote); the depth tolerance of one spacing keeps a sheet behind a thin wall
// out of the vote. The spacing is the median of `spacing`, or a thousandth of the diagonal of
// the points' bounding box when that gives no positive cell.
ImageScale ImageCell(std::vector<double> spacing, const Eigen::Matrix3Xd& pts) {
  double gap = 1.0;
  if (!spacing.empty()) {
    std::nth_element(spacing.begin(), spacing.begin() + spacing.size() / 2, spacing.end());
    gap = spacing[spacing.size() / 2];
  }
  double cell = 6.0 * gap;
  if (!(cell > 0)) {
    gap = std::max(1e-12, (pts.rowwise().maxCoeff() - pts.rowwise().minCoeff()).norm() * 1e-3);
    cell = 6.0 * gap;
  }
  return {gap, cell};
}

// A point that lies this far behind the front-most of its image cell is hidden. Estimated
// normals come from noisy points: three spacings. Accurate axes (a file's) say how far the
// points stray from their surface, sigma from the neighbours' offsets along the normal (median
// absolute offset / 0.6745): three sigmas, at least half a spacing. On clean samples of the
// bowl (a 1.1 mm wall, 1.15 mm spacing) the three spacings let the inner sheet vote with the
// outer one and 7.6% of the points were oriented inward.
double HiddenDepth(double gap, bool accurate_axes, const Eigen::Matrix3Xd& pts,
                   const std::vector<std::vector<int>>& adj, const Eigen::Matrix3Xd& normals) {
  const int n = static_cast<int>(pts.cols());
  double hidden = 3.0 * gap;
  if (accurate_axes) {
    std::vector<double> offsets;
    offsets.reserve(static_cast<size_t>(n) * kGraph);
    for (int i = 0; i < n; ++i) {
      if (!normals.col(i).allFinite()) continue;
      for (int j : adj[i]) {
        offsets.push_back(std::abs(normals.col(i).dot(pts.col(j) - pts.col(i))));
      }
    }
    double sigma = 0.0;
    if (!offsets.empty()) {
      std::nth_element(offsets.begin(), offsets.begin() + offsets.size() / 2, offsets.end());
      sigma = offsets[offsets.size() / 2] / 0.6745;
    }
    hidden = std::max(0.5 * gap, 3.0 * sigma);
  }
  return hidden;
}

// Each point's visibility votes: for the side its normal is on, and against it.
struct Votes {
  std::vector<double> vote;
  std::vector<double> against;  // the smaller side's votes, for ambiguity
};

// Stage 1: votes from kViews orthographic views (a Fibonacci lattice of directions).
Votes CollectVotes(const Eigen::Matrix3Xd& pts, const Eigen::Matrix3Xd& normals, double cell,
                   double hidden) {
  const int n = static_cast<int>(pts.cols());
  std::vector<double> vote(n, 0.0);
  std::vector<double> against(n, 0.0);
  std::vector<std::pair<std::uint64_t, int>> keys(n);
  std::vector<double> depth(n);
  const Eigen::Vector3d lo = pts.rowwise().minCoeff();
  for (int v = 0; v < kViews; ++v) {
    const Eigen::Vector3d view = ViewDirection(v);
    Eigen::Vector3d a = view.unitOrthogonal();
    Eigen::Vector3d b = view.cross(a);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d q = pts.col(i) - lo;
      const auto u = Cell(q.dot(a) / cell) + (1 << 30);
      const auto w = Cell(q.dot(b) / cell) + (1 << 30);
      keys[i] = {(static_cast<std::uint64_t>(u) << 32) ^ static_cast<std::uint64_t>(w), i};
      depth[i] = q.dot(view);
    }
    std::sort(keys.begin(), keys.end());
    for (int s = 0; s < n;) {
      int e = s;
      double front = -std::numeric_limits<double>::infinity();
      while (e < n && keys[e].first == keys[s].first) {
        front = std::max(front, depth[keys[e++].second]);
      }
      for (int t = s; t < e; ++t) {
        const int i = keys[t].second;
        if (depth[i] < front - hidden) continue;
        Vote(normals.col(i).dot(view), &vote[i], &against[i]);
      }
      s = e;
    }
  }
  return {std::move(vote), std::move(against)};
}

// Orients each point by its votes and returns which points are done: decided by the votes, or
// by their neighbourhood's centroid, or without a normal. Seen from both sides: a wall thinner
// than the depth tolerance. Its neighbourhood then holds both of the wall's sheets, and a
// point's own sheet is the side of the neighbourhood's centroid it lies on: its outward normal
// points away from that centroid.
std::vector<char> OrientByVotes(const Votes& votes, const Eigen::Matrix3Xd& pts, double gap,
                                int local_neighbours, NeighbourSearch* search,
                                Eigen::Matrix3Xd* normals) {
  const int n = static_cast<int>(pts.cols());
  const std::vector<double>& vote = votes.vote;
  const std::vector<double>& against = votes.against;
  pcl::Indices& nb = search->nb;
  std::vector<float>& d2 = search->d2;
  std::vector<char> done(n, 0);
  const int kl = std::min(std::max(local_neighbours, 3), n);
  for (int i = 0; i < n; ++i) {
    // No normal (too few neighbours for PCA): dropped later, kept out of the propagation.
    if (!normals->col(i).allFinite()) {
      normals->col(i).setZero();
      done[i] = 1;
      continue;
    }
    const double pos = vote[i], neg = -against[i];
    if (SeenFromBothSides(pos, neg)) {
      search->tree.nearestKSearch((*search->cloud)[i], kl, nb, d2);
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (auto j : nb) c += pts.col(j);
      c /= static_cast<double>(nb.size());
      const double offset = normals->col(i).dot(pts.col(i) - c);
      if (std::abs(offset) > 0.25 * gap) {
        if (offset < 0) normals->col(i) *= -1.0;
        done[i] = 1;
      }
      continue;
    }
    if (pos + against[i] < 0) normals->col(i) *= -1.0;
    if (std::abs(pos + against[i]) >= kDecisive) done[i] = 1;
  }
  return done;
}

// Seeds the component of `start` among the points not done (marked 2 while it is collected,
// then not done again): a component nobody voted in is seeded at its point farthest from its
// centroid, whose outward normal points away from the centroid. Returns the seed, now done.
int SeedComponent(int start, const std::vector<std::vector<int>>& adj, const Eigen::Matrix3Xd& pts,
                  std::vector<char>* done, Eigen::Matrix3Xd* normals) {
  std::vector<int> component;
  component.push_back(start);
  (*done)[start] = 2;
  for (size_t h = 0; h < component.size(); ++h) {
    for (int j : adj[component[h]]) {
      if (!(*done)[j]) {
        (*done)[j] = 2;
        component.push_back(j);
      }
    }
  }
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i : component) centroid += pts.col(i);
  centroid /= static_cast<double>(component.size());
  int seed = component[0];
  double far = -1.0;
  for (int i : component) {
    const double d = (pts.col(i) - centroid).squaredNorm();
    if (d > far) {
      far = d;
      seed = i;
    }
  }
  for (int i : component) (*done)[i] = 0;
  if (normals->col(seed).dot(pts.col(seed) - centroid) < 0) normals->col(seed) *= -1.0;
  (*done)[seed] = 1;
  return seed;
}

// Stage 2: propagation from the voted points (Prim's algorithm, largest |n_i . n_j| first) to
// the points not `done`, then from a seed (SeedComponent) in each component nobody voted in.
void PropagateSigns(const std::vector<std::vector<int>>& adj, const Eigen::Matrix3Xd& pts,
                    double hidden, bool accurate_axes, std::vector<char> done,
                    Eigen::Matrix3Xd* normals) {
  const int n = static_cast<int>(pts.cols());
  using Edge = std::pair<double, std::pair<int, int>>;
  std::priority_queue<Edge> heap;
  // With accurate axes an edge that leaves the tangent plane by more than the hidden depth
  // crosses to another sheet (a thin wall's other side, where |n_i . n_j| is 1 too): such
  // edges go last, so that each sheet is oriented from its own voted points.
  auto push = [&](int i) {
    for (int j : adj[i]) {
      if (done[j]) continue;
      double weight = std::abs(normals->col(i).dot(normals->col(j)));
      if (accurate_axes && std::abs(normals->col(i).dot(pts.col(j) - pts.col(i))) > hidden) {
        weight -= 2.0;
      }
      heap.push({weight, {i, j}});
    }
  };
  auto grow = [&] {
    while (!heap.empty()) {
      const auto [from, to] = heap.top().second;
      heap.pop();
      if (done[to]) continue;
      if (normals->col(from).dot(normals->col(to)) < 0) normals->col(to) *= -1.0;
      done[to] = 1;
      push(to);
    }
  };
  for (int i = 0; i < n; ++i) {
    if (done[i]) push(i);
  }
  grow();
  for (int start = 0; start < n; ++start) {
    if (done[start]) continue;
    push(SeedComponent(start, adj, pts, &done, normals));
    grow();
  }
}

}  // namespace

// Outward orientation of a complete object's normals, in two stages.
// 1. Visibility votes: the points are looked at from kViews directions spread over the sphere
//    (orthographic views). In each view a point is visible when it is within one cell of the
//    front-most point of its image cell; a visible point's outward normal must face the viewer,
//    so it collects the vote n . v. This orients thin walls and cavities (the inside of a mug is
//    seen through its opening, the inner sheet of a bowl from above, the outer from below),
//    where propagation over neighbours flips whole sheets.
// 2. Points no view saw (or with tied votes) get their sign by propagation from the voted ones
//    along a maximum spanning tree of the k-nearest-neighbour graph weighted by |n_i . n_j|
//    (Hoppe et al. 1992).
void OrientOutward(const Eigen::Matrix3Xd& points, int local_neighbours,
                   Eigen::Matrix3Xd* normals, bool accurate_axes) {
  const int n = static_cast<int>(points.cols());
  if (n == 0) return;
  NeighbourSearch search;
  search.cloud = ToCloud(points);
  search.tree.setInputCloud(search.cloud);
  NeighbourGraph graph = BuildNeighbourGraph(&search);
  // The points as the tree holds them, in single precision.
  Eigen::Matrix3Xd pts(3, n);
  for (int i = 0; i < n; ++i) pts.col(i) = (*search.cloud)[i].getVector3fMap().cast<double>();
  const ImageScale scale = ImageCell(std::move(graph.spacing), pts);
  const double hidden = HiddenDepth(scale.gap, accurate_axes, pts, graph.adj, *normals);
  const Votes votes = CollectVotes(pts, *normals, scale.cell, hidden);
  std::vector<char> done =
      OrientByVotes(votes, pts, scale.gap, local_neighbours, &search, normals);
  PropagateSigns(graph.adj, pts, hidden, accurate_axes, std::move(done), normals);
}

namespace {

// The whole check, on every point.
FileOrientation CheckEveryPoint(const Eigen::Matrix3Xd& points,
                                const std::optional<Eigen::Vector3d>& sensor,
                                int local_neighbours, Eigen::Matrix3Xd* normals,
                                std::vector<char>* disagrees) {
  const int n = static_cast<int>(points.cols());
  FileOrientation out;
  disagrees->assign(n, 0);
  if (n == 0) return out;
  Eigen::Matrix3Xd ours = *normals;
  if (sensor) {
    for (int i = 0; i < n; ++i) {
      if (ours.col(i).dot(*sensor - points.col(i)) < 0) ours.col(i) *= -1.0;
    }
  } else {
    OrientOutward(points, local_neighbours, &ours, true);
  }
  // How often neighbours on one sheet point to opposite sides, in the file and in ours: the
  // nearest neighbours whose offset along the normal is under a quarter of their distance (so
  // not across a thin wall). A file whose signs were never oriented is inconsistent at about
  // half its pairs; a one-sided sheet (a face, seen from both sides) is where our orientation
  // is the inconsistent one, and it must not overrule the file there.
  const Cloud::Ptr cloud = ToCloud(points);
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  constexpr int kPairs = 8;
  pcl::Indices nb;
  std::vector<float> d2;
  long pairs = 0, file_opposite = 0, ours_opposite = 0;
  for (int i = 0; i < n; ++i) {
    tree.nearestKSearch((*cloud)[i], std::min(kPairs + 1, n), nb, d2);
    for (auto j : nb) {
      if (static_cast<int>(j) == i) continue;
      const Eigen::Vector3d d = points.col(j) - points.col(i);
      if (std::abs(normals->col(i).dot(d)) > 0.25 * d.norm()) continue;
      ++pairs;
      file_opposite += normals->col(i).dot(normals->col(j)) < 0;
      ours_opposite += ours.col(i).dot(ours.col(j)) < 0;
    }
  }
  for (int i = 0; i < n; ++i) {
    (*disagrees)[i] = ours.col(i).dot(normals->col(i)) < 0;
    out.disagreeing += (*disagrees)[i];
  }
  if (pairs > 0 && ours_opposite > file_opposite + 0.02 * static_cast<double>(pairs)) {
    disagrees->assign(n, 0);  // ours is the less consistent: the file's normals stand
    return out;
  }
  if (out.disagreeing > kReorientFraction * n) {
    *normals = std::move(ours);
    out.reoriented = true;
    disagrees->assign(n, 0);
  }
  return out;
}

// `count` columns drawn without replacement, always the same for the same number of columns.
std::vector<int> Draw(Eigen::Index columns, int count) {
  std::vector<int> all(columns);
  std::iota(all.begin(), all.end(), 0);
  std::mt19937_64 rng(1);
  for (int k = 0; k < count; ++k) {
    std::uniform_int_distribution<Eigen::Index> pick(k, columns - 1);
    std::swap(all[k], all[pick(rng)]);
  }
  all.resize(count);
  return all;
}

// The median distance from each point to its nearest other point, and the noise of its
// neighbours' offsets along its normal (median absolute offset / 0.6745), through a grid of
// cells twice the spacing that `m` points would have on the box's faces.
std::pair<double, double> SpacingAndNoise(const Eigen::Matrix3Xd& p, const Eigen::Matrix3Xd& n) {
  const double cell = 2 * BoxFaceSpacing(p);
  if (!(cell > 0)) return {0.0, 0.0};
  const PointGrid grid(p, cell);
  std::vector<double> nearest, offsets;
  for (Eigen::Index i = 0; i < p.cols(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    grid.ForEachNear(p.col(i), [&](int j) {
      if (j == i) return;
      const Eigen::Vector3d d = p.col(j) - p.col(i);
      best = std::min(best, d.norm());
      if (d.norm() <= cell) offsets.push_back(std::abs(n.col(i).dot(d)));
    });
    if (std::isfinite(best)) nearest.push_back(best);
  }
  return {Median(std::move(nearest)), Median(std::move(offsets)) / 0.6745};
}

// Stage 1 of OrientOutward alone, on a sample, with the file's normals: whether they face the
// views that see their points. Each view's image is binned into an array (few points, so a
// small image) instead of sorted. The votes decide a point when they do in OrientOutward
// (|sum| >= 0.5, not seen from both sides); the sample agrees when none of the decided points
// faces away from its viewers and at least half of the points are decided.
bool SampleFacesItsViewers(const Eigen::Matrix3Xd& pts, const Eigen::Matrix3Xd& nrm) {
  const int m = static_cast<int>(pts.cols());
  const auto [gap, sigma] = SpacingAndNoise(pts, nrm);
  if (!(gap > 0)) return false;
  const double cell = 6.0 * gap, hidden = std::max(0.5 * gap, 3.0 * sigma);
  constexpr int kMaxSide = 1024;
  std::vector<double> vote(m, 0.0), against(m, 0.0), depth(m), front;
  std::vector<int> bin(m);
  for (int v = 0; v < kViews; ++v) {
    const Eigen::Vector3d view = ViewDirection(v);
    const Eigen::Vector3d a = view.unitOrthogonal(), b = view.cross(a);
    const Eigen::VectorXd u = (a.transpose() * pts).transpose(), w = (b.transpose() * pts).transpose();
    const double u0 = u.minCoeff(), w0 = w.minCoeff();
    // Cells counted in double and clamped before the conversion (a tiny spacing over a wide
    // view would overflow an int).
    auto cells = [&](double extent, int most) {
      return static_cast<int>(std::min(static_cast<double>(most), extent / cell));
    };
    const int nu = cells(u.maxCoeff() - u0, kMaxSide - 1) + 1;
    const int nw = cells(w.maxCoeff() - w0, kMaxSide - 1) + 1;
    front.assign(static_cast<size_t>(nu) * nw, -std::numeric_limits<double>::infinity());
    for (int i = 0; i < m; ++i) {
      const int cu = cells(u(i) - u0, nu - 1);
      const int cw = cells(w(i) - w0, nw - 1);
      bin[i] = cu * nw + cw;
      depth[i] = view.dot(pts.col(i));
      front[bin[i]] = std::max(front[bin[i]], depth[i]);
    }
    for (int i = 0; i < m; ++i) {
      if (depth[i] < front[bin[i]] - hidden) continue;
      Vote(nrm.col(i).dot(view), &vote[i], &against[i]);
    }
  }
  int decided = 0, away = 0;
  for (int i = 0; i < m; ++i) {
    const double pos = vote[i], neg = -against[i];
    if (SeenFromBothSides(pos, neg) || std::abs(pos - neg) < kDecisive) continue;
    ++decided;
    away += pos < neg;
  }
  return decided >= m / 2 && away == 0;
}

}  // namespace

// The check costs what its neighbour searches and the orientation cost on every point: 120 ms
// on a 10,002-point sphere, where planning takes 0.7 ms. It changes something only where the
// file and the front end disagree, so it looks first where that is cheap to see:
// - towards a sensor, the disagreements are one dot product per point; where there are none, the
//   neighbour search that decides between the two has nothing to decide;
// - outward, the visibility votes of OrientOutward run on a sample of kOrientationSample points
//   (drawn with a fixed seed, so the same file gives the same result) with the file's own
//   normals. When every sampled normal faces the views that see it (SampleFacesItsViewers), the
//   file's normals stand, unmarked: 2.7 ms in the nodelet on that sphere. Otherwise every point
//   is checked as before: a file whose signs are unoriented faces away at about half of them,
//   an inward one at nearly all, one wrong at 1 point in 200 (the test's) at 5 of the 1,000.
//   What the sample can miss: a file wrong at a share r of its points passes unmarked with
//   probability (1 - r)^1000, 37% at 1 in 1,000, 0.7% at 1 in 200.
FileOrientation OrientLikeTheFrontEnd(const Eigen::Matrix3Xd& points,
                                      const std::optional<Eigen::Vector3d>& sensor,
                                      int local_neighbours, Eigen::Matrix3Xd* normals,
                                      std::vector<char>* disagrees) {
  const int n = static_cast<int>(points.cols());
  if (sensor) {
    bool any = false;
    for (int i = 0; i < n && !any; ++i) any = normals->col(i).dot(*sensor - points.col(i)) < 0;
    if (!any) {
      disagrees->assign(n, 0);
      return {};
    }
  } else if (n > 2 * kOrientationSample) {
    const std::vector<int> sample = Draw(n, kOrientationSample);
    Eigen::Matrix3Xd sp(3, sample.size()), sn(3, sample.size());
    for (size_t k = 0; k < sample.size(); ++k) {
      sp.col(k) = points.col(sample[k]);
      sn.col(k) = normals->col(sample[k]);
    }
    if (SampleFacesItsViewers(sp, sn)) {
      disagrees->assign(n, 0);
      FileOrientation out;
      out.sampled = kOrientationSample;
      return out;
    }
  }
  return CheckEveryPoint(points, sensor, local_neighbours, normals, disagrees);
}

}  // namespace fcgrasp::frontend::internal
