#include "fcgrasp/frontend/export.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "format.h"

namespace fcgrasp::frontend {
namespace {

using internal::ThrowInvalid;

struct Rgb {
  int r, g, b;
};

// Saturated, mutually distinct and far from the object's grey and the axes' white (after
// Trubetskoy's "List of 20 simple, distinct colors").
constexpr std::array<Rgb, 8> kPalette = {{{230, 25, 75},
                                          {60, 180, 75},
                                          {0, 130, 200},
                                          {245, 130, 48},
                                          {145, 30, 180},
                                          {70, 200, 220},
                                          {240, 50, 230},
                                          {128, 128, 0}}};
constexpr Rgb kObjectGrey{160, 160, 160};
// Points a shape completion predicted (ObjectModel::observed false).
constexpr Rgb kPredictedBlue{90, 150, 230};
constexpr Rgb kAxisWhite{255, 255, 255};
// Cone segments are this fraction of the object's bounding-box diagonal by default: long enough
// to see, short enough not to hide the neighbouring contacts.
constexpr double kDefaultEdgeLengthRelative = 0.05;
// More object points than this make an SVG that browsers render slowly (3 circles per point).
constexpr Eigen::Index kMaxSvgPoints = 20000;

Rgb GraspColour(size_t g) { return kPalette[g % kPalette.size()]; }

void CheckGrasps(const ObjectModel& object, const std::vector<Grasp>& grasps) {
  for (size_t g = 0; g < grasps.size(); ++g) {
    const Grasp& grasp = grasps[g];
    if (grasp.edges.size() != grasp.contacts.size()) {
      ThrowInvalid("grasp ", g + 1, " has ", grasp.contacts.size(), " contacts but ",
                   grasp.edges.size(), " edge sets");
    }
    for (size_t c = 0; c < grasp.contacts.size(); ++c) {
      const int i = grasp.contacts[c];
      if (i < 0 || i >= object.size()) {
        ThrowInvalid("grasp ", g + 1, " contact ", c, " has point index ", i, ", out of range [0, ",
                     object.size(), ")");
      }
    }
  }
}

void CheckHands(const std::vector<Grasp>& grasps, const std::vector<HandShapes>& hands) {
  if (!hands.empty() && hands.size() != grasps.size()) {
    ThrowInvalid("hands: one per grasp or none, got ", hands.size(), " for ", grasps.size(),
                 " grasps");
  }
}

// A hand's shapes as line segments: each box's 12 edges between its 8 corners, each tip
// sphere's 3 great circles (planes of its axes) of kCircleSegments segments; `centres`: per
// point, the centre of its shape (the PLY's normals point away from it).
struct Wireframe {
  std::vector<Eigen::Vector3d> points, centres;
  std::vector<std::pair<int, int>> segments;
};
constexpr int kCircleSegments = 16;

Wireframe HandWireframe(const HandShapes& hand) {
  Wireframe w;
  for (const HandShapes::Box& box : hand.boxes) {
    const int first = static_cast<int>(w.points.size());
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d sign((corner & 1) ? 0.5 : -0.5, (corner & 2) ? 0.5 : -0.5,
                                 (corner & 4) ? 0.5 : -0.5);
      w.points.push_back(box.pose * sign.cwiseProduct(box.size));
      w.centres.push_back(box.pose.translation());
    }
    for (int corner = 0; corner < 8; ++corner) {
      for (int bit : {1, 2, 4}) {
        if (!(corner & bit)) w.segments.emplace_back(first + corner, first + (corner | bit));
      }
    }
  }
  constexpr double kTwoPi = 6.28318530717958647692;
  for (const HandShapes::Sphere& tip : hand.tips) {
    for (int axis = 0; axis < 3; ++axis) {
      const int first = static_cast<int>(w.points.size());
      const Eigen::Vector3d a = Eigen::Vector3d::Unit((axis + 1) % 3);
      const Eigen::Vector3d b = Eigen::Vector3d::Unit((axis + 2) % 3);
      for (int k = 0; k < kCircleSegments; ++k) {
        const double t = kTwoPi * k / kCircleSegments;
        w.points.push_back(tip.centre + tip.radius * (std::cos(t) * a + std::sin(t) * b));
        w.centres.push_back(tip.centre);
        w.segments.emplace_back(first + k, first + (k + 1) % kCircleSegments);
      }
    }
  }
  return w;
}

double BoundingBoxDiagonal(const ObjectModel& object) {
  const Eigen::Matrix3Xd& p = object.points();
  return (p.rowwise().maxCoeff() - p.rowwise().minCoeff()).norm();
}

double DefaultEdgeLength(const ObjectModel& object) {
  const double diag = BoundingBoxDiagonal(object);
  // Points that all coincide (an explicit torque scale allows that) still get visible cones.
  return kDefaultEdgeLengthRelative * (diag > 0.0 ? diag : object.torque_scale());
}

// The direction of segment j of a contact: -f/|f|, towards the finger; false when f has none.
bool SegmentDirection(const Eigen::Vector3d& f, Eigen::Vector3d* d) {
  const double norm = f.norm();
  if (!(std::isfinite(norm) && norm > 0.0)) return false;
  *d = -f / norm;
  return true;
}

std::string FormatQuality(double q) {
  if (!std::isfinite(q)) return "n/a";
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out.precision(6);
  out << q;
  return out.str();
}

void OpenForWriting(std::ofstream& out, const std::string& path) {
  out.open(path, std::ios::out | std::ios::trunc);
  if (!out) {
    const int error = errno;
    throw std::runtime_error(path + ": cannot write (" +
                             (error ? std::strerror(error) : "cannot open the file") + ")");
  }
  out.imbue(std::locale::classic());
}

void FinishWriting(std::ofstream& out, const std::string& path) {
  out.close();
  if (out.fail()) throw std::runtime_error(path + ": cannot write: the write failed");
}

std::ostream& operator<<(std::ostream& out, const Rgb& c) {
  return out << c.r << ' ' << c.g << ' ' << c.b;
}

std::string Hex(const Rgb& c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c.r, c.g, c.b);
  return buf;
}

std::string EscapeXml(const std::string& s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        // Control characters are not allowed in XML 1.0 text.
        if (static_cast<unsigned char>(ch) >= 0x20 || ch == '\t') out += ch;
    }
  }
  return out;
}

// The hands the SVG draws: those of the first kDrawnHands grasps.
std::vector<Wireframe> DrawnHands(const std::vector<HandShapes>& hands) {
  std::vector<Wireframe> drawn_hands;
  for (size_t g = 0; g < hands.size() && g < kDrawnHands; ++g) {
    drawn_hands.push_back(HandWireframe(hands[g]));
  }
  return drawn_hands;
}

// The SVG's pixel layout: three square drawing areas of kInner px in panels of kPanel px.
constexpr double kWidth = 1200, kPanel = 400, kInner = 360, kTop = 95, kLegendTop = 490,
                 kLegendLine = 20;

struct SvgView {
  const char* name;
  int u, v;  // object axes drawn right and up
};
constexpr std::array<SvgView, 3> kInputViews = {{{"front (x right, z up)", 0, 2},
                                                 {"side (y right, z up)", 1, 2},
                                                 {"top (x right, y up)", 0, 1}}};
constexpr std::array<SvgView, 3> kTableViews = {{{"front (the table's up is up)", 0, 2},
                                                 {"side (the table's up is up)", 1, 2},
                                                 {"top (looking down on the table)", 0, 1}}};

// The drawing's frame: the input's, or the table's (rows x, y, z with z up); `*table` tells
// which (the table's when `up` is finite and non-zero).
Eigen::Matrix3d DrawingFrame(const Eigen::Vector3d& up, bool* table) {
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
  *table = up.allFinite() && up.norm() > 0;
  if (*table) {
    const Eigen::Vector3d z = up.normalized();
    Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z.x() * z;
    if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY() - z.y() * z;
    x.normalize();
    frame.row(0) = x;
    frame.row(1) = z.cross(x);
    frame.row(2) = z;
  }
  return frame;
}

// The extent of everything drawn, in the drawing's frame: the object's points, its grasps' cone
// segments and the drawn hands.
void DrawnExtent(const ObjectModel& object, const std::vector<Grasp>& grasps,
                 const std::vector<Wireframe>& drawn_hands, const Eigen::Matrix3d& frame,
                 double length, Eigen::Vector3d* lo_out, Eigen::Vector3d* hi_out) {
  const Eigen::Matrix3Xd drawn = frame * object.points();
  Eigen::Vector3d lo = drawn.rowwise().minCoeff();
  Eigen::Vector3d hi = drawn.rowwise().maxCoeff();
  for (const Grasp& grasp : grasps) {
    for (size_t c = 0; c < grasp.contacts.size(); ++c) {
      for (Eigen::Index j = 0; j < grasp.edges[c].cols(); ++j) {
        Eigen::Vector3d d;
        if (!SegmentDirection(grasp.edges[c].col(j), &d)) continue;
        const Eigen::Vector3d tip = drawn.col(grasp.contacts[c]) + length * frame * d;
        lo = lo.cwiseMin(tip);
        hi = hi.cwiseMax(tip);
      }
    }
  }
  for (const Wireframe& w : drawn_hands) {
    for (const Eigen::Vector3d& p : w.points) {
      if (!p.allFinite()) continue;
      lo = lo.cwiseMin(frame * p);
      hi = hi.cwiseMax(frame * p);
    }
  }
  *lo_out = lo;
  *hi_out = hi;
}

// Where the three views draw a point: the drawing's frame, the views' axes and one scale for
// the three views, about the middle of everything drawn.
struct Projection {
  Eigen::Matrix3d frame;
  const std::array<SvgView, 3>* views;
  Eigen::Vector3d mid;
  double scale;  // px per object unit

  // Pixel position of p (input frame) in view k; false when not finite.
  bool Project(int k, const Eigen::Vector3d& input, double* x, double* y) const {
    const Eigen::Vector3d p = frame * input;
    const SvgView& view = (*views)[k];
    *x = k * kPanel + kPanel / 2 + (p(view.u) - mid(view.u)) * scale;
    *y = kTop + kInner / 2 - (p(view.v) - mid(view.v)) * scale;
    return std::isfinite(*x) && std::isfinite(*y);
  }
};

// One scale for the three views, from the extent of everything drawn.
Projection FitProjection(const ObjectModel& object, const std::vector<Grasp>& grasps,
                         const std::vector<Wireframe>& drawn_hands, const Eigen::Vector3d& up,
                         double length) {
  Projection projection;
  bool table = false;
  projection.frame = DrawingFrame(up, &table);
  Eigen::Vector3d lo, hi;
  DrawnExtent(object, grasps, drawn_hands, projection.frame, length, &lo, &hi);
  projection.mid = (lo + hi) / 2.0;
  const double extent = (hi - lo).maxCoeff();
  projection.scale = extent > 0.0 ? kInner / extent : 1.0;
  projection.views = table ? &kTableViews : &kInputViews;
  return projection;
}

// The SVG's opening: its size, white background, title and the scale's note.
void WriteSvgHeader(std::ostream& out, const std::string& title, double height, double scale) {
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << kWidth << ' ' << height << "\">\n"
      << "<rect x=\"0\" y=\"0\" width=\"" << kWidth << "\" height=\"" << height
      << "\" fill=\"white\"/>\n"
      << "<text x=\"" << kWidth / 2 << "\" y=\"28\" text-anchor=\"middle\" "
      << "font-family=\"sans-serif\" font-size=\"18\">" << EscapeXml(title) << "</text>\n";
  std::ostringstream note;
  note.imbue(std::locale::classic());
  note.precision(4);
  note << "same scale in all views: 100 px = " << 100.0 / scale << " object units";
  out << "<text x=\"" << kWidth / 2 << "\" y=\"50\" text-anchor=\"middle\" "
      << "font-family=\"sans-serif\" font-size=\"12\" fill=\"#555555\">" << note.str()
      << "</text>\n";
}

// The object's points in view k, at most kMaxSvgPoints of them.
void WriteSvgPoints(std::ostream& out, int k, const Projection& projection,
                    const ObjectModel& object) {
  const Eigen::Index n = object.size();
  const Eigen::Index shown = std::min(n, kMaxSvgPoints);
  double x, y;
  for (Eigen::Index s = 0; s < shown; ++s) {
    // Evenly spaced indices, the same every time.
    const Eigen::Index i = shown == n ? s : static_cast<Eigen::Index>((s * n) / shown);
    if (!projection.Project(k, object.points().col(i), &x, &y)) continue;
    out << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"1.2\" fill=\""
        << Hex(object.observed()[i] ? kObjectGrey : kPredictedBlue) << "\"/>\n";
  }
}

// The drawn hands' wireframes in view k, in their grasps' colours.
void WriteSvgHands(std::ostream& out, int k, const Projection& projection,
                   const std::vector<Wireframe>& drawn_hands) {
  double x, y;
  for (size_t g = 0; g < drawn_hands.size(); ++g) {
    const std::string colour = Hex(GraspColour(g));
    for (const auto& [a, b] : drawn_hands[g].segments) {
      double x2, y2;
      if (!projection.Project(k, drawn_hands[g].points[static_cast<size_t>(a)], &x, &y)) continue;
      if (!projection.Project(k, drawn_hands[g].points[static_cast<size_t>(b)], &x2, &y2)) {
        continue;
      }
      out << "<line class=\"hand\" x1=\"" << x << "\" y1=\"" << y << "\" x2=\"" << x2 << "\" y2=\""
          << y2 << "\" stroke=\"" << colour << "\" stroke-width=\"0.8\" stroke-opacity=\"0.6\"/>\n";
    }
  }
}

// The grasps' contacts in view k: each contact's cone segments and a disc on it.
void WriteSvgGrasps(std::ostream& out, int k, const Projection& projection,
                    const ObjectModel& object, const std::vector<Grasp>& grasps, double length) {
  double x, y;
  for (size_t g = 0; g < grasps.size(); ++g) {
    const Grasp& grasp = grasps[g];
    const std::string colour = Hex(GraspColour(g));
    for (size_t c = 0; c < grasp.contacts.size(); ++c) {
      const Eigen::Vector3d p = object.points().col(grasp.contacts[c]);
      if (!projection.Project(k, p, &x, &y)) continue;
      for (Eigen::Index j = 0; j < grasp.edges[c].cols(); ++j) {
        Eigen::Vector3d d;
        double x2, y2;
        if (!SegmentDirection(grasp.edges[c].col(j), &d)) continue;
        if (!projection.Project(k, p + length * d, &x2, &y2)) continue;
        out << "<line x1=\"" << x << "\" y1=\"" << y << "\" x2=\"" << x2 << "\" y2=\"" << y2
            << "\" stroke=\"" << colour << "\" stroke-width=\"1.5\"/>\n";
      }
      // A contact on a predicted point has a dashed ring.
      const bool seen = object.observed()[grasp.contacts[c]];
      out << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"5\" fill=\"" << colour
          << (seen ? "\" stroke=\"black\" stroke-width=\"0.8\"/>\n"
                   : "\" stroke=\"black\" stroke-width=\"1.2\" stroke-dasharray=\"2,1.5\"/>\n");
    }
  }
}

// View k's panel: its frame and name, the object's points, the drawn hands and the grasps.
void WriteSvgPanel(std::ostream& out, int k, const Projection& projection,
                   const ObjectModel& object, const std::vector<Grasp>& grasps,
                   const std::vector<Wireframe>& drawn_hands, double length) {
  const double left = k * kPanel;
  out << "<g>\n<rect x=\"" << left + (kPanel - kInner) / 2 - 10 << "\" y=\"" << kTop - 10
      << "\" width=\"" << kInner + 20 << "\" height=\"" << kInner + 20
      << "\" fill=\"none\" stroke=\"#cccccc\"/>\n"
      << "<text x=\"" << left + kPanel / 2 << "\" y=\"" << kTop - 18
      << "\" text-anchor=\"middle\" font-family=\"sans-serif\" font-size=\"14\">"
      << (*projection.views)[k].name << "</text>\n";
  WriteSvgPoints(out, k, projection, object);
  WriteSvgHands(out, k, projection, drawn_hands);
  WriteSvgGrasps(out, k, projection, object, grasps, length);
  out << "</g>\n";
}

// The legend under the panels: a line per grasp, and one for the predicted points if any.
void WriteSvgLegend(std::ostream& out, const ObjectModel& object, const std::vector<Grasp>& grasps,
                    size_t drawn_hands) {
  for (size_t g = 0; g < grasps.size(); ++g) {
    const double y = kLegendTop + kLegendLine * static_cast<double>(g);
    out << "<rect x=\"20\" y=\"" << y - 11 << "\" width=\"12\" height=\"12\" fill=\""
        << Hex(GraspColour(g)) << "\"/>\n"
        << "<text x=\"40\" y=\"" << y << "\" font-family=\"sans-serif\" font-size=\"13\">grasp "
        << g + 1 << ": basis quality " << FormatQuality(grasps[g].basis_quality) << ", test "
        << ToString(grasps[g].test) << (g < drawn_hands ? ", its hand drawn" : "") << "</text>\n";
  }
  if (object.predicted_points() > 0) {
    const double y = kLegendTop + kLegendLine * static_cast<double>(grasps.size());
    out << "<circle cx=\"26\" cy=\"" << y - 5 << "\" r=\"4\" fill=\"" << Hex(kObjectGrey)
        << "\"/>\n<circle cx=\"40\" cy=\"" << y - 5 << "\" r=\"4\" fill=\"" << Hex(kPredictedBlue)
        << "\"/>\n<text x=\"52\" y=\"" << y << "\" font-family=\"sans-serif\" font-size=\"13\">"
        << "grey: seen points; blue: " << object.predicted_points()
        << " points predicted by the completion (a dashed ring: a contact on one)</text>\n";
  }
}

}  // namespace

void WriteGraspPly(const std::string& path, const ObjectModel& object,
                   const std::vector<Grasp>& grasps, double edge_length,
                   const std::vector<HandShapes>& hands) {
  if (std::isinf(edge_length)) ThrowInvalid("edge length must be finite, got ", edge_length);
  CheckGrasps(object, grasps);
  CheckHands(grasps, hands);
  const double length = edge_length > 0.0 ? edge_length : DefaultEdgeLength(object);

  struct Vertex {
    Eigen::Vector3d p, n;
    Rgb colour;
  };
  struct Edge {
    int a, b;
    Rgb colour;
  };
  std::vector<Vertex> vertices;
  std::vector<Edge> edges;
  std::vector<std::string> layout;
  for (size_t g = 0; g < grasps.size(); ++g) {
    const Grasp& grasp = grasps[g];
    const Rgb colour = GraspColour(g);
    const size_t first = object.size() + vertices.size();
    for (size_t c = 0; c < grasp.contacts.size(); ++c) {
      const Eigen::Vector3d p = object.points().col(grasp.contacts[c]);
      const Eigen::Vector3d n = object.normals().col(grasp.contacts[c]);
      const int contact = object.size() + static_cast<int>(vertices.size());
      vertices.push_back({p, n, colour});
      for (Eigen::Index j = 0; j < grasp.edges[c].cols(); ++j) {
        Eigen::Vector3d d;
        if (!SegmentDirection(grasp.edges[c].col(j), &d)) continue;
        edges.push_back({contact, object.size() + static_cast<int>(vertices.size()), colour});
        vertices.push_back({p + length * d, n, colour});
      }
      edges.push_back({contact, object.size() + static_cast<int>(vertices.size()), kAxisWhite});
      vertices.push_back({p + length * n, n, kAxisWhite});
    }
    std::ostringstream line;
    line.imbue(std::locale::classic());
    line << "comment grasp " << g + 1 << ": ";
    if (grasp.contacts.empty()) {
      line << "no vertices";
    } else {
      line << "vertices " << first << " to " << object.size() + vertices.size() - 1;
    }
    line << ", " << grasp.contacts.size() << " contacts, colour " << colour << ", basis quality "
         << FormatQuality(grasp.basis_quality) << ", test " << ToString(grasp.test);
    layout.push_back(line.str());
  }
  for (size_t g = 0; g < hands.size() && g < kDrawnHands; ++g) {
    const Wireframe w = HandWireframe(hands[g]);
    const int first = object.size() + static_cast<int>(vertices.size());
    for (size_t k = 0; k < w.points.size(); ++k) {
      const Eigen::Vector3d out = w.points[k] - w.centres[k];
      vertices.push_back({w.points[k], out.norm() > 0 ? out.normalized() : out, GraspColour(g)});
    }
    for (const auto& [a, b] : w.segments) edges.push_back({first + a, first + b, GraspColour(g)});
    std::ostringstream line;
    line.imbue(std::locale::classic());
    line << "comment hand of grasp " << g + 1 << ": vertices " << first << " to "
         << object.size() + vertices.size() - 1 << ", " << hands[g].boxes.size()
         << " collision boxes (8 corners, 12 edges each) and " << hands[g].tips.size()
         << " tip spheres (3 great circles of " << kCircleSegments << " segments each), colour "
         << GraspColour(g);
    layout.push_back(line.str());
  }

  std::ofstream out;
  OpenForWriting(out, path);
  out.precision(9);
  out << "ply\nformat ascii 1.0\n"
      << "comment fcgrasp grasps; normals point out of the object, forces into it\n"
      << "comment vertices 0 to " << object.size() - 1 << ": the object's points, grey "
      << kObjectGrey << "\n"
      << "comment per contact: the contact point p (grasp colour); per cone edge force f the end "
         "p - L f/|f|, outside the object (grasp colour); the cone axis end p + L n (white)\n"
      << "comment edges: contact to cone-edge end (grasp colour), contact to axis end (white); "
         "L = "
      << length << "\n";
  for (const std::string& line : layout) out << line << "\n";
  out << "element vertex " << object.size() + vertices.size() << "\n"
      << "property float x\nproperty float y\nproperty float z\n"
      << "property float nx\nproperty float ny\nproperty float nz\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      << "element edge " << edges.size() << "\n"
      << "property int vertex1\nproperty int vertex2\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      << "end_header\n";
  auto write_vertex = [&out](const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Rgb& c) {
    out << p.x() << ' ' << p.y() << ' ' << p.z() << ' ' << n.x() << ' ' << n.y() << ' ' << n.z()
        << ' ' << c << '\n';
  };
  for (int i = 0; i < object.size(); ++i) {
    write_vertex(object.points().col(i), object.normals().col(i),
                 object.observed()[i] ? kObjectGrey : kPredictedBlue);
  }
  for (const Vertex& v : vertices) write_vertex(v.p, v.n, v.colour);
  for (const Edge& e : edges) out << e.a << ' ' << e.b << ' ' << e.colour << '\n';
  FinishWriting(out, path);
}

void WriteGraspSvg(const std::string& path, const ObjectModel& object,
                   const std::vector<Grasp>& grasps, const std::string& title,
                   const Eigen::Vector3d& up, const std::vector<HandShapes>& hands) {
  CheckGrasps(object, grasps);
  CheckHands(grasps, hands);
  const std::vector<Wireframe> drawn_hands = DrawnHands(hands);
  const double length = DefaultEdgeLength(object);
  const double height =
      kLegendTop +
      kLegendLine * static_cast<double>(grasps.size() + (object.predicted_points() > 0 ? 1 : 0)) +
      10;
  const Projection projection = FitProjection(object, grasps, drawn_hands, up, length);

  std::ofstream out;
  OpenForWriting(out, path);
  out.setf(std::ios::fixed);
  out.precision(2);
  WriteSvgHeader(out, title, height, projection.scale);
  for (int k = 0; k < 3; ++k) {
    WriteSvgPanel(out, k, projection, object, grasps, drawn_hands, length);
  }
  WriteSvgLegend(out, object, grasps, drawn_hands.size());
  out << "</svg>\n";
  FinishWriting(out, path);
}

}  // namespace fcgrasp::frontend
