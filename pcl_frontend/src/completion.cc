// Completion of a single view: the candidates (completion_symmetry.cc, completion_primitive.cc),
// judged by the same visibility test, and the choice between them.
#include <algorithm>
#include <cstdio>
#include <future>
#include <sstream>
#include <system_error>
#include <thread>

#include "stages.h"

namespace fcgrasp::frontend::internal {

namespace {

// Fewest object points a completion works from.
constexpr int kMinCompletionPoints = 30;
// Largest median surface variation (lambda0 / (l0 + l1 + l2) of the normals' PCA) of a view that
// is a surface: a plane's is 0, a 4 cm cylinder's about 0.01 at the default neighbourhood, and
// a scatter of points in a volume (foliage, a net, a sensor's ghost points) 0.2 to 0.33. Nothing
// mirrors or fits such points meaningfully.
constexpr double kMaxSurfaceVariation = 0.15;

// A primitive must explain at least this share of the seen points (within the tolerance).
constexpr double kMinFit = 0.7;
// A candidate must add at least this many points per seen point: less completes nothing.
constexpr double kMinAdded = 0.1;
// Free-space shares within this of each other tie (Rank decides).
constexpr double kTie = 0.02;

std::string Percent(double share) {
  char text[16];
  std::snprintf(text, sizeof text, "%.0f%%", 100.0 * share);
  return text;
}

}  // namespace

double FreeSpaceShare(const ViewToComplete& v, const Eigen::Matrix3Xd& points,
                      std::vector<int>* kept, std::vector<int>* on_surface) {
  kept->clear();
  if (on_surface) on_surface->clear();
  long free = 0, judged = 0;
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const Eigen::Vector3d q = points.col(i);
    // Under the table is solid: nothing there, and nothing seen either.
    if (v.support.table && v.support.Height(q) < -v.tolerance) continue;
    const SensorView::Seen seen = v.view.Classify(q, v.tolerance);
    if (seen == SensorView::Seen::kSurface) {  // on the seen surface: not new
      if (on_surface) on_surface->push_back(static_cast<int>(i));
      continue;
    }
    ++judged;
    if (seen == SensorView::Seen::kFree) {
      ++free;
      continue;
    }
    kept->push_back(static_cast<int>(i));
  }
  return judged ? static_cast<double>(free) / static_cast<double>(judged) : 0.0;
}

CompletedShape CompleteSeenView(const Eigen::Matrix3Xd& p, const std::vector<int>& finite,
                                const Eigen::Vector3d& sensor,
                                const std::optional<Eigen::Vector4d>& table,
                                const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& normals,
                                const Eigen::VectorXd& curvature, const PipelineOptions& o,
                                std::string* candidates, const Neighbourhoods* neighbourhoods) {
  const Eigen::Index seen = points.cols();
  if (seen < kMinCompletionPoints) {
    Fail("completion needs at least ", kMinCompletionPoints, " points of the object, got ", seen);
  }
  Support support;
  if (table) {
    support.up = table->head<3>();
    support.offset = (*table)(3);
    support.table = true;
  } else {
    support.up = o.up->normalized();
    support.offset = -(support.up.transpose() * points).minCoeff();
  }
  std::vector<double> variation(curvature.data(), curvature.data() + seen);
  std::nth_element(variation.begin(), variation.begin() + seen / 2, variation.end());
  if (variation[static_cast<size_t>(seen / 2)] > kMaxSurfaceVariation) {
    std::ostringstream why;
    why << "no completion explains the view: its points do not form a surface (median surface "
           "variation "
        << variation[static_cast<size_t>(seen / 2)] << ", more than " << kMaxSurfaceVariation
        << "; a plane's is 0, a scatter's about 0.3)";
    throw CompletionFailed(why.str());
  }
  std::vector<int> all(static_cast<size_t>(seen));
  for (Eigen::Index i = 0; i < seen; ++i) all[static_cast<size_t>(i)] = static_cast<int>(i);
  const double spacing = MedianSpacing(points, all);
  if (!(spacing > 0)) Fail("cannot complete ", seen, " coincident points");
  const Eigen::Vector3d centre = points.rowwise().mean();
  const double extent = (points.rowwise().maxCoeff() - points.rowwise().minCoeff()).norm();
  const SensorView view(p, finite, sensor, centre, spacing / (centre - sensor).norm(), extent);
  const ViewToComplete v{points,
                         normals,
                         view,
                         support,
                         spacing,
                         std::max(2.0 * spacing, 3.0 * std::max(0.0, o.noise)),
                         o.normal_neighbours,
                         o.normal_radius,
                         o.noise,
                         o.threads,
                         neighbourhoods};
  return CompleteView(v, o.complete, candidates);
}

namespace {

// Marks `s` failed when it contradicts the view, and appends its figures to `candidates`.
void Judge(CompletedShape* s, double seen, std::string* candidates) {
  if (s->failure.empty() && s->fit < kMinFit) {
    s->failure = "fits " + Percent(s->fit) + " of the seen points";
  }
  if (s->failure.empty() && s->free_space > kMaxFreeSpace) {
    s->failure = Percent(s->free_space) + " of its points where the sensor saw empty space";
  }
  if (s->failure.empty() && s->points.cols() < kMinAdded * seen) {
    s->failure = "adds " + std::to_string(s->points.cols()) + " unseen points";
  }
  if (!candidates->empty()) candidates->append("; ");
  candidates->append(s->name + ": ");
  candidates->append(s->failure.empty()
                         ? Percent(s->free_space) + " in empty space, fits " + Percent(s->fit)
                         : s->failure);
}

// On a tie, a primitive goes before a mirror image (its surface is closed and its normals
// exact), and a vertical mirror before the horizontal one: most standing objects are symmetric
// about a vertical plane (Bohg et al.), and a standing apple or box about both, where the
// vertical mirror's image, the back, is what grasps need.
int Rank(const CompletedShape& s) {
  if (s.name == "horizontal symmetry") return 0;
  return s.name == "symmetry" ? 1 : 2;
}

// The best of the candidates that explain the view, or -1: the least free space; on a tie the
// higher Rank, then the better fit.
int Best(const std::vector<CompletedShape>& shapes) {
  int best = -1;
  for (size_t k = 0; k < shapes.size(); ++k) {
    const CompletedShape& s = shapes[k];
    // The union of two images and the spine's image are chosen after (below), in place of a
    // mirror image that won.
    if (!s.failure.empty() || s.name == "two symmetries" || s.name == "spine symmetry") continue;
    if (best < 0) {
      best = static_cast<int>(k);
      continue;
    }
    const CompletedShape& b = shapes[static_cast<size_t>(best)];
    const bool tie = std::abs(s.free_space - b.free_space) <= kTie;
    const bool better = tie ? (Rank(s) != Rank(b) ? Rank(s) > Rank(b) : s.fit > b.fit)
                            : s.free_space < b.free_space;
    if (better) best = static_cast<int>(k);
  }
  return best;
}

}  // namespace

CompletedShape CompleteView(const ViewToComplete& v, Completion how, std::string* candidates) {
  const bool mirror = how == Completion::kSymmetry || how == Completion::kAuto;
  const bool primitive = how == Completion::kPrimitive || how == Completion::kAuto;
  const QuietPcl quiet;
  // The primitives' fits and the mirrors' searches share nothing but the view: with more than
  // one thread, the fits run beside the mirrors (the mug scan: 52 ms of fits beside the
  // mirrors' 90). Each is deterministic, so the candidates are the same either way.
  std::future<std::vector<CompletedShape>> fits;
  const int threads =
      v.threads > 0 ? v.threads : static_cast<int>(std::thread::hardware_concurrency());
  if (primitive && mirror && threads > 1) {
    try {
      fits = std::async(std::launch::async, [&v] { return CompleteByPrimitives(v); });
    } catch (const std::system_error&) {
      // no thread to be had: the fits run after the mirrors, on this one
    }
  }
  std::vector<CompletedShape> shapes;
  if (mirror) {
    try {
      for (CompletedShape& s : CompleteByMirrors(v)) shapes.push_back(std::move(s));
    } catch (...) {
      if (fits.valid()) fits.wait();  // the fits read `v`: they end before it goes
      throw;
    }
  }
  if (fits.valid()) {
    for (CompletedShape& s : fits.get()) shapes.push_back(std::move(s));
  } else if (primitive) {
    for (CompletedShape& s : CompleteByPrimitives(v)) shapes.push_back(std::move(s));
  }
  const double seen = static_cast<double>(v.points.cols());
  candidates->clear();
  for (CompletedShape& s : shapes) Judge(&s, seen, candidates);
  int best = Best(shapes);
  // An object lying on its side (the horizontal image explains the view best) is taken as
  // symmetric about both planes when the vertical image and their union explain the view too:
  // the horizontal image alone never predicts its far side (completion_symmetry.cc).
  const auto explaining = [&](const char* name) {
    for (size_t k = 0; k < shapes.size(); ++k) {
      if (shapes[k].name == name && shapes[k].failure.empty()) return static_cast<int>(k);
    }
    return -1;
  };
  if (best >= 0 && shapes[static_cast<size_t>(best)].name == "horizontal symmetry" &&
      explaining("symmetry") >= 0 && explaining("two symmetries") >= 0) {
    best = explaining("two symmetries");
  }
  // A lying elongated object's far side is its spine's image when that explains the view: no
  // one plane of a banana or a hammer mirrors its near side onto its far side.
  const bool mirrored = best >= 0 && (shapes[static_cast<size_t>(best)].name == "symmetry" ||
                                      shapes[static_cast<size_t>(best)].name == "horizontal symmetry" ||
                                      shapes[static_cast<size_t>(best)].name == "two symmetries");
  if (mirrored && explaining("spine symmetry") >= 0) best = explaining("spine symmetry");
  if (best < 0) throw CompletionFailed("no completion explains the view (" + *candidates + ")");
  return std::move(shapes[static_cast<size_t>(best)]);
}

}  // namespace fcgrasp::frontend::internal
