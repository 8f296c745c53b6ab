#include "fcgrasp/frontend/export.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "fcgrasp/builtin_objects.h"
#include "test_utilities/closure_oracle.h"

namespace fcgrasp::frontend {
namespace {

using ::testing::HasSubstr;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / ("fcgrasp_export_test_" + name)).string();
}

struct PlyVertex {
  Eigen::Vector3d p, n;
  std::array<int, 3> rgb;
};
struct PlyEdge {
  long a, b;
  std::array<int, 3> rgb;
};
struct Ply {
  std::vector<PlyVertex> vertices;
  std::vector<PlyEdge> edges;
  std::vector<std::string> comments;
};

// Reads the PLY back line by line, checking that the header's counts and property lists match
// what follows.
Ply ParsePly(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "ply");
  std::getline(in, line);
  EXPECT_EQ(line, "format ascii 1.0");
  Ply ply;
  long vertices = -1, edges = -1;
  std::string element;
  std::map<std::string, std::vector<std::string>> properties;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "comment") {
      ply.comments.push_back(line);
    } else if (word == "element") {
      long count = -1;
      words >> element >> count;
      (element == "vertex" ? vertices : edges) = count;
    } else if (word == "property") {
      std::string type, name;
      words >> type >> name;
      properties[element].push_back(type + " " + name);
    } else {
      ADD_FAILURE() << "unexpected header line '" << line << "'";
    }
  }
  EXPECT_EQ(line, "end_header");
  EXPECT_THAT(properties["vertex"],
              ::testing::ElementsAre("float x", "float y", "float z", "float nx", "float ny",
                                     "float nz", "uchar red", "uchar green", "uchar blue"));
  EXPECT_THAT(properties["edge"], ::testing::ElementsAre("int vertex1", "int vertex2", "uchar red",
                                                         "uchar green", "uchar blue"));
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  EXPECT_GE(vertices, 0);
  EXPECT_GE(edges, 0);
  EXPECT_EQ(static_cast<long>(lines.size()), vertices + edges) << "lines after the header";
  if (static_cast<long>(lines.size()) != vertices + edges) return ply;
  for (long i = 0; i < vertices + edges; ++i) {
    std::istringstream words(lines[i]);
    if (i < vertices) {
      PlyVertex v;
      words >> v.p.x() >> v.p.y() >> v.p.z() >> v.n.x() >> v.n.y() >> v.n.z() >> v.rgb[0] >>
          v.rgb[1] >> v.rgb[2];
      ply.vertices.push_back(v);
    } else {
      PlyEdge e;
      words >> e.a >> e.b >> e.rgb[0] >> e.rgb[1] >> e.rgb[2];
      ply.edges.push_back(e);
    }
    std::string rest;
    EXPECT_TRUE(!words.fail() && !(words >> rest)) << "line " << i << ": '" << lines[i] << "'";
  }
  return ply;
}

class ExportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    SynthesisOptions o;
    o.seed = 5;
    o.grasps = 2;
    result_ = PlanGrasps(object_, o);
    ASSERT_EQ(result_.grasps.size(), 2u);
    for (const Grasp& g : result_.grasps) {
      EXPECT_TRUE(test::ExactlyForceClosure(GraspWrenches(object_, g)));
    }
  }
  const ObjectModel object_ = MakeBuiltinObject("sphere");
  SynthesisResult result_;
};

TEST_F(ExportTest, PlyHasTheObjectTheContactsAndOutwardCones) {
  const std::string path = TempPath("grasps.ply");
  const std::vector<Grasp>& grasps = result_.grasps;
  WriteGraspPly(path, object_, grasps);
  const Ply ply = ParsePly(Slurp(path));
  // 5% of the object's bounding-box diagonal.
  const double length =
      0.05 * (object_.points().rowwise().maxCoeff() - object_.points().rowwise().minCoeff()).norm();

  int expected_vertices = object_.size(), expected_edges = 0;
  for (const Grasp& g : grasps) {
    for (const Eigen::Matrix3Xd& e : g.edges) {
      expected_vertices += 2 + static_cast<int>(e.cols());
      expected_edges += 1 + static_cast<int>(e.cols());
    }
  }
  ASSERT_EQ(static_cast<int>(ply.vertices.size()), expected_vertices);
  ASSERT_EQ(static_cast<int>(ply.edges.size()), expected_edges);
  for (int i = 0; i < object_.size(); ++i) {
    EXPECT_LT((ply.vertices[i].p - object_.points().col(i)).norm(), 1e-9);
    EXPECT_LT((ply.vertices[i].n - object_.normals().col(i)).norm(), 1e-8);
    EXPECT_EQ(ply.vertices[i].rgb, (std::array<int, 3>{160, 160, 160}));
  }
  for (const PlyEdge& e : ply.edges) {
    ASSERT_GE(e.a, 0);
    ASSERT_LT(e.a, static_cast<long>(ply.vertices.size()));
    ASSERT_GE(e.b, 0);
    ASSERT_LT(e.b, static_cast<long>(ply.vertices.size()));
    EXPECT_GE(e.a, object_.size()) << "a segment starts on an object point";
  }

  // Walk the documented layout: per contact, the contact, its cone-edge ends, its axis end.
  size_t v = object_.size(), edge = 0;
  std::vector<std::array<int, 3>> colours;
  for (const Grasp& g : grasps) {
    const std::array<int, 3> colour = ply.vertices[v].rgb;
    colours.push_back(colour);
    EXPECT_NE(colour, (std::array<int, 3>{160, 160, 160}));
    EXPECT_NE(colour, (std::array<int, 3>{255, 255, 255}));
    for (size_t c = 0; c < g.contacts.size(); ++c) {
      const Eigen::Vector3d p = object_.points().col(g.contacts[c]);
      const Eigen::Vector3d n = object_.normals().col(g.contacts[c]);
      const size_t contact = v++;
      EXPECT_LT((ply.vertices[contact].p - p).norm(), 1e-9) << "contact " << c;
      EXPECT_EQ(ply.vertices[contact].rgb, colour);
      for (Eigen::Index j = 0; j < g.edges[c].cols(); ++j, ++v, ++edge) {
        const PlyEdge& e = ply.edges[edge];
        EXPECT_EQ(e.a, static_cast<long>(contact));
        EXPECT_EQ(e.b, static_cast<long>(v));
        EXPECT_EQ(e.rgb, colour);
        const Eigen::Vector3d segment = ply.vertices[v].p - ply.vertices[contact].p;
        EXPECT_GT(segment.dot(n), 0.0) << "cone edge drawn inside the object";
        EXPECT_NEAR(segment.norm(), length, 1e-8);
        // Against the force: the finger is outside, pushing in.
        EXPECT_LT((segment / length + g.edges[c].col(j).normalized()).norm(), 1e-6);
      }
      const PlyEdge& axis = ply.edges[edge++];
      EXPECT_EQ(axis.a, static_cast<long>(contact));
      EXPECT_EQ(axis.b, static_cast<long>(v));
      EXPECT_EQ(axis.rgb, (std::array<int, 3>{255, 255, 255}));
      EXPECT_LT((ply.vertices[v].p - (p + length * n)).norm(), 1e-8);
      ++v;
    }
  }
  EXPECT_EQ(v, ply.vertices.size());
  EXPECT_NE(colours[0], colours[1]);
  EXPECT_THAT(ply.comments, ::testing::Contains(HasSubstr("grasp 2: vertices")));
}

TEST_F(ExportTest, PlyEdgeLengthIsTheGivenOne) {
  const std::string path = TempPath("long.ply");
  WriteGraspPly(path, object_, result_.grasps, 0.02);
  const Ply ply = ParsePly(Slurp(path));
  ASSERT_EQ(ply.edges.size(), 2u * 4 * (3 + 1));
  for (const PlyEdge& e : ply.edges) {
    EXPECT_NEAR((ply.vertices[e.b].p - ply.vertices[e.a].p).norm(), 0.02, 1e-8);
  }
}

// Every attribute value of every tag, by name, in order of appearance.
struct SvgTag {
  std::string name;
  std::map<std::string, std::string> attributes;
};

std::vector<SvgTag> ScanTags(const std::string& text) {
  std::vector<SvgTag> tags;
  size_t at = 0;
  while ((at = text.find('<', at)) != std::string::npos) {
    const size_t end = text.find('>', at);
    if (end == std::string::npos) {
      ADD_FAILURE() << "unterminated tag at " << at;
      break;
    }
    const std::string body = text.substr(at + 1, end - at - 1);
    at = end + 1;
    SvgTag tag;
    size_t i = 0;
    while (i < body.size() && !std::isspace(static_cast<unsigned char>(body[i]))) ++i;
    tag.name = body.substr(0, i);
    while (true) {
      const size_t eq = body.find("=\"", i);
      if (eq == std::string::npos) break;
      const size_t close = body.find('"', eq + 2);
      if (close == std::string::npos) {
        ADD_FAILURE() << "unterminated attribute in <" << body << ">";
        break;
      }
      size_t name_start = eq;
      while (name_start > 0 && !std::isspace(static_cast<unsigned char>(body[name_start - 1]))) {
        --name_start;
      }
      tag.attributes[body.substr(name_start, eq - name_start)] =
          body.substr(eq + 2, close - eq - 2);
      i = close + 1;
    }
    tags.push_back(tag);
  }
  return tags;
}

double Number(const SvgTag& tag, const std::string& name) {
  const auto it = tag.attributes.find(name);
  if (it == tag.attributes.end()) {
    ADD_FAILURE() << "<" << tag.name << "> has no " << name;
    return NAN;
  }
  char* end = nullptr;
  const double value = std::strtod(it->second.c_str(), &end);
  EXPECT_TRUE(*end == '\0' && std::isfinite(value))
      << "<" << tag.name << "> " << name << "=\"" << it->second << "\"";
  return value;
}

std::string Hex(const std::array<int, 3>& rgb) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
  return buf;
}

TEST_F(ExportTest, SvgHasThreeEqualScaleViewsInsideTheViewBoxAndALegend) {
  const std::string ply_path = TempPath("colours.ply"), path = TempPath("grasps.svg");
  const std::vector<Grasp>& grasps = result_.grasps;
  WriteGraspPly(ply_path, object_, grasps);
  WriteGraspSvg(path, object_, grasps, "sphere & <friends>");
  const std::string text = Slurp(path);
  const Ply ply = ParsePly(Slurp(ply_path));

  ASSERT_EQ(text.rfind("<?xml", 0), 0u);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_THAT(text, HasSubstr("sphere &amp; &lt;friends&gt;"));
  const std::vector<SvgTag> tags = ScanTags(text);
  ASSERT_GE(tags.size(), 3u);
  EXPECT_EQ(tags[0].name, "?xml");
  ASSERT_EQ(tags[1].name, "svg");
  EXPECT_EQ(tags[1].attributes.at("xmlns"), "http://www.w3.org/2000/svg");
  EXPECT_EQ(tags.back().name, "/svg");
  EXPECT_EQ(text.substr(text.size() - 7), "</svg>\n");
  std::istringstream view_box(tags[1].attributes.at("viewBox"));
  double x0, y0, width, height;
  view_box >> x0 >> y0 >> width >> height;
  ASSERT_FALSE(view_box.fail());
  EXPECT_EQ(x0, 0);
  EXPECT_EQ(y0, 0);
  EXPECT_NEAR(width, 1200, 1e-9);
  EXPECT_NEAR(Number(tags[1], "width"), width, 1e-9);
  EXPECT_NEAR(Number(tags[1], "height"), height, 1e-9);

  std::map<std::string, int> open_close;
  std::map<std::string, std::vector<Eigen::Vector2d>> circles;  // centres by fill colour
  for (size_t k = 2; k < tags.size(); ++k) {
    const SvgTag& t = tags[k];
    EXPECT_NE(t.name, "svg") << "a second <svg>";
    if (t.name == "g" || t.name == "text") ++open_close[t.name];
    if (t.name == "/g" || t.name == "/text") --open_close[t.name.substr(1)];
    for (const char* x : {"x", "cx", "x1", "x2"}) {
      if (t.attributes.count(x)) {
        EXPECT_GE(Number(t, x), 0);
        EXPECT_LE(Number(t, x), width);
      }
    }
    for (const char* y : {"y", "cy", "y1", "y2"}) {
      if (t.attributes.count(y)) {
        EXPECT_GE(Number(t, y), 0);
        EXPECT_LE(Number(t, y), height);
      }
    }
    if (t.name == "circle") {
      circles[t.attributes.at("fill")].emplace_back(Number(t, "cx"), Number(t, "cy"));
    }
  }
  EXPECT_EQ(open_close["g"], 0);
  EXPECT_EQ(open_close["text"], 0);
  EXPECT_EQ(circles["#a0a0a0"].size(), 3u * object_.size());
  for (const std::string view :
       {">front (x right, z up)<", ">side (y right, z up)<", ">top (x right, y up)<"}) {
    EXPECT_THAT(text, HasSubstr(view));
  }

  // Contacts: in the colour the PLY gave the grasp, once per view, at one scale in all views.
  size_t v = object_.size();
  std::vector<std::string> colours;
  for (size_t g = 0; g < grasps.size(); ++g) {
    const std::string colour = Hex(ply.vertices[v].rgb);
    for (const Eigen::Matrix3Xd& e : grasps[g].edges) v += 2 + e.cols();
    colours.push_back(colour);
    const std::vector<Eigen::Vector2d>& c = circles[colour];
    const size_t n = grasps[g].contacts.size();
    ASSERT_EQ(c.size(), 3 * n) << "grasp " << g + 1 << " colour " << colour;
    // Circles come view by view; pixels per unit from the front view's x.
    const auto point = [&](size_t i) { return object_.points().col(grasps[g].contacts[i]); };
    size_t far = 1;
    for (size_t i = 1; i < n; ++i) {
      if (std::abs(point(i).x() - point(0).x()) > std::abs(point(far).x() - point(0).x())) far = i;
    }
    const double scale = (c[far].x() - c[0].x()) / (point(far).x() - point(0).x());
    EXPECT_GT(scale, 100.0);
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d d = point(i) - point(0);
      const Eigen::Vector2d front = c[0] + scale * Eigen::Vector2d(d.x(), -d.z());
      const Eigen::Vector2d side = c[n] + scale * Eigen::Vector2d(d.y(), -d.z());
      const Eigen::Vector2d top = c[2 * n] + scale * Eigen::Vector2d(d.x(), -d.y());
      EXPECT_LT((c[i] - front).norm(), 0.05) << "front view, contact " << i;
      EXPECT_LT((c[n + i] - side).norm(), 0.05) << "side view, contact " << i;
      EXPECT_LT((c[2 * n + i] - top).norm(), 0.05) << "top view, contact " << i;
    }
    // The panels share the vertical (front, side) and horizontal (front, top) coordinates.
    EXPECT_NEAR(c[0].y(), c[n].y(), 0.011);
    EXPECT_NEAR(c[0].x() + 800, c[2 * n].x(), 0.011);

    const std::string label = "grasp " + std::to_string(g + 1) + ": basis quality ";
    const size_t at = text.find(label);
    ASSERT_NE(at, std::string::npos) << label;
    EXPECT_NEAR(std::strtod(text.c_str() + at + label.size(), nullptr), grasps[g].basis_quality,
                1e-5 * grasps[g].basis_quality);
    EXPECT_THAT(text.substr(at, 60), HasSubstr(", test basis<"));
  }
  EXPECT_NE(colours[0], colours[1]);
  EXPECT_EQ(circles.size(), 3u);  // grey and the two grasps' colours
}

TEST(ExportSubsetTest, SvgDrawsAtMost20000ObjectPoints) {
  constexpr int kPoints = 25000;
  Eigen::Matrix3Xd p(3, kPoints), n(3, kPoints);
  for (int i = 0; i < kPoints; ++i) {
    // A spiral on the unit sphere.
    const double z = 1.0 - (2.0 * i + 1) / kPoints, r = std::sqrt(1 - z * z), a = 2.4 * i;
    n.col(i) = Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z);
    p.col(i) = n.col(i);
  }
  const std::string path = TempPath("many.svg");
  WriteGraspSvg(path, ObjectModel(p, n), {}, "many points");
  const std::string text = Slurp(path);
  size_t circles = 0;
  for (size_t at = 0; (at = text.find("<circle", at)) != std::string::npos; ++at) ++circles;
  EXPECT_EQ(circles, 3u * 20000);
  WriteGraspSvg(path + "2", ObjectModel(p, n), {}, "many points");
  EXPECT_EQ(Slurp(path + "2"), text) << "the subset is not deterministic";
}

// With the table's up direction, the views are drawn in the table's frame: a pole standing
// along the input's y (a camera frame's "down", say) stands tall in the front view.
TEST(ExportSubsetTest, SvgInTheTablesFrameStandsAStandingObjectUp) {
  constexpr int kPoints = 400;
  Eigen::Matrix3Xd p(3, kPoints), n(3, kPoints);
  for (int i = 0; i < kPoints; ++i) {
    const double a = 0.7 * i;
    n.col(i) = Eigen::Vector3d(std::cos(a), 0.0, std::sin(a));
    p.col(i) = 0.02 * n.col(i) + Eigen::Vector3d(0.0, 0.5 * i / kPoints, 0.0);
  }
  const ObjectModel pole(p, n);
  // The circles of the first panel (the front view): their extents across and up.
  auto front_extent = [](const std::string& text, double* across, double* along) {
    double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
    for (size_t at = 0; (at = text.find("<circle cx=\"", at)) != std::string::npos; ++at) {
      const double x = std::strtod(text.c_str() + at + 12, nullptr);
      const size_t cy = text.find("cy=\"", at);
      const double y = std::strtod(text.c_str() + cy + 4, nullptr);
      if (x >= 400) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
    *across = x1 - x0;
    *along = y1 - y0;
  };
  double across = 0, along = 0;
  const std::string input = TempPath("pole.svg"), table = TempPath("pole_table.svg");
  WriteGraspSvg(input, pole, {}, "pole");
  front_extent(Slurp(input), &across, &along);
  EXPECT_LT(along, across + 1.0) << "in the input's frame the pole points out of the front view";
  WriteGraspSvg(table, pole, {}, "pole", Eigen::Vector3d(0.0, -2.0, 0.0));
  const std::string text = Slurp(table);
  EXPECT_THAT(text, HasSubstr("front (the table's up is up)"));
  front_extent(text, &across, &along);
  EXPECT_GT(along, 10 * across) << "the pole stands in the table's frame";
}

// A hand of one 2 x 4 x 6 cm box turned 90 degrees about z at (0.1, 0, 0) and one tip sphere
// of radius 1 cm at (0, 0, 0.08); the second grasp's hand the same moved by 1 cm in y.
std::vector<HandShapes> TwoHands() {
  std::vector<HandShapes> hands(2);
  for (int g = 0; g < 2; ++g) {
    HandShapes::Box box;
    box.pose.translate(Eigen::Vector3d(0.1, 0.01 * g, 0));
    box.pose.rotate(Eigen::AngleAxisd(3.14159265358979323846 / 2, Eigen::Vector3d::UnitZ()));
    box.size = Eigen::Vector3d(0.02, 0.04, 0.06);
    hands[g].boxes.push_back(box);
    hands[g].tips.push_back({Eigen::Vector3d(0, 0.01 * g, 0.08), 0.01});
  }
  return hands;
}

TEST_F(ExportTest, PlyDrawsEachHandsBoxesAndTipSpheres) {
  const std::string path = TempPath("hands.ply");
  WriteGraspPly(path, object_, result_.grasps, 0, TwoHands());
  const Ply ply = ParsePly(Slurp(path));
  const std::string plain_path = TempPath("no_hands.ply");
  WriteGraspPly(plain_path, object_, result_.grasps);
  const Ply plain = ParsePly(Slurp(plain_path));
  // Per hand: 8 corners and 12 edges for the box, 3 circles of 16 points and segments for the tip.
  ASSERT_EQ(ply.vertices.size(), plain.vertices.size() + 2 * (8 + 48));
  ASSERT_EQ(ply.edges.size(), plain.edges.size() + 2 * (12 + 48));
  const size_t first = plain.vertices.size();
  // The first hand's box corners: x in 0.1 -/+ 0.02 (its y size, turned onto x), y -/+ 0.01, z -/+ 0.03.
  for (size_t k = first; k < first + 8; ++k) {
    const Eigen::Vector3d p = ply.vertices[k].p;
    EXPECT_NEAR(std::abs(p.x() - 0.1), 0.02, 1e-6) << k;
    EXPECT_NEAR(std::abs(p.y()), 0.01, 1e-6) << k;
    EXPECT_NEAR(std::abs(p.z()), 0.03, 1e-6) << k;
    // In the first grasp's colour: its first contact's, the vertex after the object's points.
    EXPECT_EQ(ply.vertices[k].rgb, ply.vertices[static_cast<size_t>(object_.size())].rgb);
  }
  // Every box edge is one of its three lengths; every tip point 1 cm from its centre.
  const size_t first_edge = plain.edges.size();
  for (size_t e = first_edge; e < first_edge + 12; ++e) {
    const double d = (ply.vertices[ply.edges[e].a].p - ply.vertices[ply.edges[e].b].p).norm();
    EXPECT_TRUE(std::abs(d - 0.02) < 1e-6 || std::abs(d - 0.04) < 1e-6 || std::abs(d - 0.06) < 1e-6)
        << d;
  }
  for (size_t k = first + 8; k < first + 56; ++k) {
    EXPECT_NEAR((ply.vertices[k].p - Eigen::Vector3d(0, 0, 0.08)).norm(), 0.01, 1e-6);
  }
  bool named = false;
  for (const std::string& c : ply.comments) {
    named = named || c.find("comment hand of grasp 2: vertices " + std::to_string(first + 56) +
                            " to " + std::to_string(first + 111)) == 0;
  }
  EXPECT_TRUE(named);
  EXPECT_THROW(WriteGraspPly(path, object_, result_.grasps, 0, {HandShapes{}}),
               std::invalid_argument);
}

TEST_F(ExportTest, SvgDrawsTheFirstGraspsHands) {
  const std::string path = TempPath("hands.svg");
  std::vector<HandShapes> hands = TwoHands();
  // Three grasps, three hands: only the first kDrawnHands (2) are drawn.
  std::vector<Grasp> grasps = result_.grasps;
  grasps.push_back(result_.grasps[0]);
  hands.push_back(hands[0]);
  WriteGraspSvg(path, object_, grasps, "hands", Eigen::Vector3d::Zero(), hands);
  const std::string svg = Slurp(path);
  size_t lines = 0;
  for (size_t at = svg.find("class=\"hand\""); at != std::string::npos;
       at = svg.find("class=\"hand\"", at + 1)) {
    ++lines;
  }
  EXPECT_EQ(lines, 3 * kDrawnHands * (12 + 48));  // three views
  EXPECT_THAT(svg, HasSubstr("grasp 1: basis quality"));
  EXPECT_THAT(svg, HasSubstr(", its hand drawn</text>"));
  EXPECT_THROW(WriteGraspSvg(path, object_, grasps, "hands", Eigen::Vector3d::Zero(),
                             {HandShapes{}}),
               std::invalid_argument);
}

TEST_F(ExportTest, NonFiniteEdgesAreSkippedNotWritten) {
  std::vector<Grasp> grasps = result_.grasps;
  grasps[0].edges[1].col(0).setConstant(NAN);
  grasps[1].edges[0].col(2).setZero();
  const std::string ply_path = TempPath("nan.ply"), svg_path = TempPath("nan.svg");
  WriteGraspPly(ply_path, object_, grasps);
  WriteGraspSvg(svg_path, object_, grasps, "skipped edges");
  const std::string ply_text = Slurp(ply_path), svg_text = Slurp(svg_path);
  for (const std::string* text : {&ply_text, &svg_text}) {
    EXPECT_EQ(text->find("nan"), std::string::npos);
    EXPECT_EQ(text->find("inf"), std::string::npos);
  }
  EXPECT_EQ(ParsePly(ply_text).edges.size(), 2u * 4 * (3 + 1) - 2);
  size_t lines = 0;
  for (size_t at = 0; (at = svg_text.find("<line", at)) != std::string::npos; ++at) ++lines;
  EXPECT_EQ(lines, 3u * (2 * 4 * 3 - 2));
}

TEST_F(ExportTest, UnwritablePathThrowsNamingIt) {
  const std::string path = "/nonexistent-fcgrasp-dir/out";
  for (const std::string ext : {".ply", ".svg"}) {
    try {
      if (ext == ".ply") {
        WriteGraspPly(path + ext, object_, result_.grasps);
      } else {
        WriteGraspSvg(path + ext, object_, result_.grasps, "x");
      }
      FAIL() << "no error for " << path + ext;
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), HasSubstr(path + ext + ": cannot write"));
    }
  }
}

TEST_F(ExportTest, ContactOutsideTheObjectThrows) {
  std::vector<Grasp> grasps = result_.grasps;
  grasps[1].contacts[2] = object_.size();
  EXPECT_THROW(WriteGraspPly(TempPath("bad.ply"), object_, grasps), std::invalid_argument);
  EXPECT_THROW(WriteGraspSvg(TempPath("bad.svg"), object_, grasps, ""), std::invalid_argument);
  grasps = result_.grasps;
  grasps[0].edges.pop_back();
  EXPECT_THROW(WriteGraspPly(TempPath("bad.ply"), object_, grasps), std::invalid_argument);
}

}  // namespace
}  // namespace fcgrasp::frontend
