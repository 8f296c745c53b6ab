#include "fcgrasp/frontend/surface.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace fcgrasp::frontend {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

bool HostIsBigEndian() {
  const uint16_t one = 1;
  unsigned char first_byte = 0;
  std::memcpy(&first_byte, &one, 1);
  return first_byte == 0;
}

template <typename T>
void Append(std::string* out, T value, bool big_endian = false) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if (big_endian != HostIsBigEndian()) std::reverse(bytes, bytes + sizeof(T));
  out->append(bytes, sizeof(T));
}

std::string Exact(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.17g", value);
  return buffer;
}

// Values chosen so that any rounding or byte-order mistake changes them.
Eigen::Matrix3Xd SamplePoints() {
  Eigen::Matrix3Xd points(3, 3);
  points << 0.1, -2.5e-3, 1e10,  //
      1.0 / 3.0, 7.0, -123.456,  //
      -0.0, 42.125, 6.02214076e23;
  return points;
}

Eigen::Matrix3Xd SampleNormals() {
  Eigen::Matrix3Xd normals(3, 3);
  normals << 1, 0, 0.6,  //
      0, -1, 0.8,        //
      0.2, 0.3, -0.9;
  return normals;
}

Eigen::Matrix3Xd AsFloat(const Eigen::Matrix3Xd& m) { return m.cast<float>().cast<double>(); }

std::string AsciiRow(const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& normals, int i,
                     const std::string& separator = " ") {
  std::string row;
  for (int r = 0; r < (normals.cols() > 0 ? 6 : 3); ++r) {
    if (r > 0) row += separator;
    row += Exact(r < 3 ? points(r, i) : normals(r - 3, i));
  }
  return row;
}

// Bitwise-exact comparison (so -0.0 and 0.0 differ, and NaN equals NaN).
bool SameBits(const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b) {
  return a.cols() == b.cols() &&
         (a.size() == 0 ||
          std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0);
}

void ExpectExact(const Surface& surface, const Eigen::Matrix3Xd& points,
                 const Eigen::Matrix3Xd& normals) {
  ASSERT_EQ(surface.points.cols(), points.cols());
  ASSERT_EQ(surface.normals.cols(), normals.cols());
  EXPECT_TRUE(SameBits(surface.points, points)) << surface.points << "\nvs\n" << points;
  EXPECT_TRUE(SameBits(surface.normals, normals)) << surface.normals << "\nvs\n" << normals;
}

std::vector<Eigen::Vector3i> Triangles(std::initializer_list<std::array<int, 3>> list) {
  std::vector<Eigen::Vector3i> out;
  for (const auto& t : list) out.emplace_back(t[0], t[1], t[2]);
  return out;
}

class SurfaceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = ::testing::TempDir() + "surface_test_XXXXXX";
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override {
    std::error_code error;
    std::filesystem::remove_all(dir_, error);
  }

  std::string Write(const std::string& name, const std::string& contents) {
    const std::string path = dir_ + "/" + name;
    std::ofstream out(path, std::ios::binary);
    out << contents;
    return path;
  }

  // The message must be one line naming the file and the problem.
  void ExpectError(const std::string& path, const std::string& problem) {
    std::string message = "<no exception>";
    try {
      LoadSurface(path);
    } catch (const LoadError& error) {
      message = error.what();
    }
    EXPECT_THAT(message, AllOf(HasSubstr(path + ": "), HasSubstr(problem), Not(HasSubstr("\n"))));
  }

  // Either reads or throws a LoadError naming the file; anything else (another exception, a
  // crash, a sanitizer report) fails.
  void ExpectThrowsOrReads(const std::string& path) {
    try {
      const Surface surface = LoadSurface(path);
      for (const Eigen::Vector3i& t : surface.triangles) {
        ASSERT_TRUE(t.minCoeff() >= 0 && t.maxCoeff() < surface.points.cols()) << t.transpose();
      }
      ASSERT_TRUE(surface.normals.cols() == 0 || surface.normals.cols() == surface.points.cols());
    } catch (const LoadError& error) {
      EXPECT_THAT(error.what(), AllOf(HasSubstr(path + ": "), Not(HasSubstr("\n"))));
    }
  }

  std::string dir_;
};

// ---------------------------------------------------------------------------------------------
// Dispatch

TEST_F(SurfaceTest, UnknownExtensionListsTheKnownOnes) {
  const std::string path = Write("x.foo", "1 2 3\n");
  try {
    LoadSurface(path);
    FAIL() << "no exception";
  } catch (const LoadError& error) {
    EXPECT_EQ(std::string(error.what()),
              path +
                  ": unsupported extension '.foo' (known: .pcd .ply .obj .stl .off .xyz .txt "
                  ".pts)");
  }
  ExpectError(Write("noext", "1 2 3\n"), "no file extension (known: .pcd");
}

TEST_F(SurfaceTest, MissingFileDirectoryAndEmptyFile) {
  const std::string missing = dir_ + "/missing.ply";
  try {
    LoadSurface(missing);
    FAIL() << "no exception";
  } catch (const LoadError& error) {
    EXPECT_EQ(std::string(error.what()), missing + ": cannot open (No such file or directory)");
  }
  std::filesystem::create_directory(dir_ + "/folder.xyz");
  ExpectError(dir_ + "/folder.xyz", "is a directory");
  for (const std::string name : {"e.ply", "e.pcd", "e.xyz", "e.obj", "e.stl", "e.off"}) {
    ExpectError(Write(name, ""), "file is empty");
  }
}

TEST_F(SurfaceTest, LoadErrorIsARuntimeError) {
  EXPECT_THROW(LoadSurface(dir_ + "/missing.xyz"), std::runtime_error);
}

// ---------------------------------------------------------------------------------------------
// PLY

std::string AsciiPly(const std::string& before_vertex = "", const std::string& after_vertex = "",
                     const std::string& before_body = "", const std::string& after_body = "",
                     bool normals = true) {
  std::string ply =
      "ply\nformat ascii 1.0\ncomment made by hand\nobj_info test\n" + before_vertex +
      "element vertex 3\nproperty double x\nproperty double y\nproperty double z\n" +
      (normals ? "property double nx\nproperty double ny\nproperty double nz\n" : "") +
      after_vertex + "end_header\n" + before_body;
  const Eigen::Matrix3Xd n = normals ? SampleNormals() : Eigen::Matrix3Xd();
  for (int i = 0; i < 3; ++i) ply += AsciiRow(SamplePoints(), n, i) + "\n";
  return ply + after_body;
}

TEST_F(SurfaceTest, AsciiPly) {
  const Surface s = LoadSurface(Write("mesh.ply", AsciiPly()));
  ExpectExact(s, SamplePoints(), SampleNormals());
  EXPECT_TRUE(s.triangles.empty());
  EXPECT_FALSE(s.viewpoint);
  EXPECT_EQ(s.width, 0);
  EXPECT_EQ(s.height, 0);
}

TEST_F(SurfaceTest, AsciiPlyWithoutNormals) {
  ExpectExact(LoadSurface(Write("mesh.ply", AsciiPly("", "", "", "", false))), SamplePoints(),
              Eigen::Matrix3Xd());
}

TEST_F(SurfaceTest, AsciiPlyWithCrlfAndUppercaseExtension) {
  std::string crlf;
  for (char c : AsciiPly()) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  ExpectExact(LoadSurface(Write("mesh.PLY", crlf)), SamplePoints(), SampleNormals());
}

TEST_F(SurfaceTest, AsciiPlyFacesBeforeAndAfterVerticesAreFanTriangulated) {
  const std::string faces = "element face 2\nproperty list uchar int vertex_indices\n";
  const std::string rows = "3 0 1 2\n4 2 1 0 1\n";
  const auto expected = Triangles({{0, 1, 2}, {2, 1, 0}, {2, 0, 1}});
  for (const bool before : {true, false}) {
    SCOPED_TRACE(before);
    const Surface s = LoadSurface(
        Write("faces.ply", before ? AsciiPly(faces, "", rows) : AsciiPly("", faces, "", rows)));
    ExpectExact(s, SamplePoints(), SampleNormals());
    EXPECT_EQ(s.triangles, expected);
  }
}

TEST_F(SurfaceTest, PlyFaceWithVertexIndexNameAndOtherProperties) {
  const std::string faces =
      "element face 1\nproperty uchar flags\nproperty list uchar float texcoord\n"
      "property list ushort uint vertex_index\nproperty float quality\n"
      "element edge 1\nproperty int vertex1\nproperty int vertex2\n";
  const Surface s =
      LoadSurface(Write("vi.ply", AsciiPly("", faces, "", "7 2 0.5 0.25 3 2 0 1 0.5\n0 1\n")));
  EXPECT_EQ(s.triangles, Triangles({{2, 0, 1}}));
}

TEST_F(SurfaceTest, AsciiPlyPassesNanAndInfThrough) {
  const Surface s = LoadSurface(Write("nan.ply",
                                      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                                      "property float y\nproperty float z\nproperty float nx\n"
                                      "property float ny\nproperty float nz\nend_header\n"
                                      "nan -inf +1.5 inf NaN 0\n"));
  EXPECT_TRUE(std::isnan(s.points(0, 0)));
  EXPECT_EQ(s.points(1, 0), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.points(2, 0), 1.5);
  EXPECT_EQ(s.normals(0, 0), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(s.normals(1, 0)));
}

// A binary PLY whose vertex element has extra scalar and list properties, in shuffled order,
// with a face element (a triangle and a quad) before or after it.
template <typename T>
std::string BinaryPly(bool big_endian, const std::string& type_name, bool face_before,
                      bool face_after, bool normals = true) {
  const std::string format = big_endian ? "binary_big_endian" : "binary_little_endian";
  const std::string face_header =
      "element face 2\nproperty list uchar int vertex_indices\nproperty list uint8 short extra\n";
  std::string ply = "ply\r\nformat " + format + " 1.0\ncomment shuffled\n";
  if (face_before) ply += face_header;
  const std::string n = normals ? "" : "unused_";
  ply += "element vertex 3\nproperty " + type_name + " " + n + "nx\nproperty " + type_name +
         " x\nproperty uchar red\nproperty list uint8 float32 texcoords\nproperty " + type_name +
         " y\nproperty " + type_name + " " + n + "ny\nproperty " + type_name + " z\nproperty " +
         type_name + " " + n + "nz\nproperty short quality\n";
  if (face_after) ply += face_header;
  ply += "end_header\n";
  const auto faces = [&] {
    Append<uint8_t>(&ply, 3, big_endian);
    for (int32_t v : {0, 1, 2}) Append<int32_t>(&ply, v, big_endian);
    Append<uint8_t>(&ply, 1, big_endian);
    Append<int16_t>(&ply, -1, big_endian);
    Append<uint8_t>(&ply, 4, big_endian);
    for (int32_t v : {1, 2, 0, 2}) Append<int32_t>(&ply, v, big_endian);
    Append<uint8_t>(&ply, 0, big_endian);
  };
  if (face_before) faces();
  const Eigen::Matrix3Xd p = SamplePoints(), nn = SampleNormals();
  for (int i = 0; i < 3; ++i) {
    Append<T>(&ply, static_cast<T>(nn(0, i)), big_endian);
    Append<T>(&ply, static_cast<T>(p(0, i)), big_endian);
    Append<uint8_t>(&ply, 200, big_endian);
    Append<uint8_t>(&ply, static_cast<uint8_t>(i), big_endian);  // list of i floats
    for (int k = 0; k < i; ++k) Append<float>(&ply, 0.5f, big_endian);
    Append<T>(&ply, static_cast<T>(p(1, i)), big_endian);
    Append<T>(&ply, static_cast<T>(nn(1, i)), big_endian);
    Append<T>(&ply, static_cast<T>(p(2, i)), big_endian);
    Append<T>(&ply, static_cast<T>(nn(2, i)), big_endian);
    Append<int16_t>(&ply, -7, big_endian);
  }
  if (face_after) faces();
  return ply;
}

TEST_F(SurfaceTest, BinaryPlyBothByteOrdersDoubleAndFloatWithFaces) {
  const auto expected = Triangles({{0, 1, 2}, {1, 2, 0}, {1, 0, 2}});
  for (const bool big_endian : {false, true}) {
    for (const bool face_before : {false, true}) {
      SCOPED_TRACE(::testing::Message()
                   << "big_endian " << big_endian << " face_before " << face_before);
      const Surface d = LoadSurface(
          Write("d.ply", BinaryPly<double>(big_endian, "double", face_before, !face_before)));
      ExpectExact(d, SamplePoints(), SampleNormals());
      EXPECT_EQ(d.triangles, expected);
      const Surface f = LoadSurface(
          Write("f.ply", BinaryPly<float>(big_endian, "float32", face_before, !face_before)));
      ExpectExact(f, AsFloat(SamplePoints()), AsFloat(SampleNormals()));
      EXPECT_EQ(f.triangles, expected);
    }
  }
}

TEST_F(SurfaceTest, BinaryPlyWithoutNormalsOrFaces) {
  const Surface s =
      LoadSurface(Write("p.ply", BinaryPly<float>(true, "float", false, false, false)));
  ExpectExact(s, AsFloat(SamplePoints()), Eigen::Matrix3Xd());
  EXPECT_TRUE(s.triangles.empty());
}

TEST_F(SurfaceTest, BinaryPlyIntegerTypes) {
  std::string ply =
      "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty int16 x\n"
      "property uint8 y\nproperty int z\nproperty char nx\nproperty uint ny\nproperty ushort nz\n"
      "end_header\n";
  Append<int16_t>(&ply, -300, true);
  Append<uint8_t>(&ply, 250, true);
  Append<int32_t>(&ply, -70000, true);
  Append<int8_t>(&ply, -1, true);
  Append<uint32_t>(&ply, 4000000000u, true);
  Append<uint16_t>(&ply, 65535, true);
  const Surface s = LoadSurface(Write("ints.ply", ply));
  EXPECT_EQ(s.points(0, 0), -300);
  EXPECT_EQ(s.points(1, 0), 250);
  EXPECT_EQ(s.points(2, 0), -70000);
  EXPECT_EQ(s.normals(0, 0), -1);
  EXPECT_EQ(s.normals(1, 0), 4000000000.0);
  EXPECT_EQ(s.normals(2, 0), 65535);
}

TEST_F(SurfaceTest, AsciiPlyWithExtraAndListPropertiesInVertex) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty list uchar float tex\nproperty float z\n"
      "property float ny\nproperty uchar red\nproperty float y\nproperty float x\n"
      "property float nz\nproperty float nx\nend_header\n"
      "2 0.25 0.75 3 0.5 9 2 1 0 0\n"
      "0 -3 1 0 -2 -1 0.5 0\n";
  Eigen::Matrix3Xd points(3, 2), normals(3, 2);
  points << 1, -1, 2, -2, 3, -3;
  normals << 0, 0, 0.5, 1, 0, 0.5;
  ExpectExact(LoadSurface(Write("extra.ply", ply)), points, normals);
}

TEST_F(SurfaceTest, PlyIncompleteNormalsOrPositions) {
  ExpectError(Write("a.ply",
                    "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                    "property float nx\nproperty float nz\nend_header\n1 2 3 4\n"),
              "no positions (vertex properties z missing)");
  ExpectError(
      Write("b.ply",
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
            "property float z\nproperty float nx\nproperty float ny\nend_header\n1 2 3 4 5\n"),
      "incomplete normals (vertex properties nz missing)");
}

TEST_F(SurfaceTest, PlyFaceIndexOutOfRangeNamesFaceAndIndex) {
  const std::string faces = "element face 3\nproperty list uchar int vertex_indices\n";
  ExpectError(Write("a.ply", AsciiPly("", faces, "", "3 0 1 2\n3 0 1 2\n3 0 3 1\n")),
              "face 2: vertex index 3 out of range (3 vertices)");
  ExpectError(Write("b.ply", AsciiPly("", faces, "", "3 0 1 2\n3 -1 1 2\n3 0 1 2\n")),
              "face 1: vertex index -1 out of range (3 vertices)");
  ExpectError(Write("c.ply", AsciiPly("", faces, "", "3 0 1 2\n2 0 1\n3 0 1 2\n")),
              "face 1 has 2 vertices, expected at least 3");
  ExpectError(Write("d.ply", AsciiPly("", faces, "", "3 0 1 2\n3 0 1.5 2\n3 0 1 2\n")),
              "face 1: vertex index 1.5 is not an integer");
  ExpectError(
      Write("e.ply", AsciiPly("", "element face 1\nproperty int vertex_indices\n", "", "0\n")),
      "element 'face' has no list property vertex_indices or vertex_index");
  std::string ply = BinaryPly<float>(false, "float", false, true);
  const size_t first_index = ply.size() - 2 * 1 - 4 * 4 - 2 - 1 - 3 * 4;
  std::string bad;
  Append<int32_t>(&bad, 70000);
  ply.replace(first_index + 4, 4, bad);  // the second corner of face 0
  ExpectError(Write("f.ply", ply), "face 0: vertex index 70000 out of range (3 vertices)");
}

TEST_F(SurfaceTest, PlyListCountPastTheEnd) {
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uint int vertex_indices\nend_header\n";
  for (int i = 0; i < 9; ++i) Append<float>(&ply, 1.0f);
  Append<uint32_t>(&ply, 4000000000u);
  for (int32_t v : {0, 1, 2}) Append<int32_t>(&ply, v);
  ExpectError(Write("list.ply", ply), "truncated: data ends in element 'face' entry 0 of 1");
  ply = AsciiPly("", "element face 1\nproperty list uchar int vertex_indices\n", "", "5 0 1 2\n");
  ExpectError(Write("list_ascii.ply", ply), "truncated: data ends in element 'face' entry 0 of 1");
}

TEST_F(SurfaceTest, TruncatedBinaryPly) {
  const std::string ply = BinaryPly<float>(false, "float", false, false);
  ExpectError(Write("mesh.ply", ply.substr(0, ply.size() - 1)), "truncated");
  const std::string header_only = ply.substr(0, ply.find("end_header\n") + 11);
  ExpectError(Write("header.ply", header_only), "truncated: element 'vertex' declares 3 entries");
  const std::string faces = BinaryPly<float>(true, "float", false, true);
  ExpectError(Write("faces.ply", faces.substr(0, faces.size() - 3)),
              "truncated: data ends in element 'face' entry 1 of 2");
}

TEST_F(SurfaceTest, PlyHeaderWithHugeCountsDoesNotAllocate) {
  ExpectError(Write("huge.ply",
                    "ply\nformat ascii 1.0\nelement vertex 1000000000000000\nproperty float x\n"
                    "property float y\nproperty float z\nend_header\n1 2 3\n"),
              "truncated: data ends in element 'vertex' entry 1 of 1000000000000000");
  ExpectError(
      Write("huge_faces.ply", AsciiPly("",
                                       "element face 1000000000000\nproperty list uchar int "
                                       "vertex_indices\n",
                                       "", "3 0 1 2\n")),
      "truncated: data ends in element 'face' entry 1 of 1000000000000");
}

TEST_F(SurfaceTest, PlyWithZeroVertices) {
  ExpectError(Write("empty.ply",
                    "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                    "property float z\nend_header\n"),
              "vertex element has zero points");
}

TEST_F(SurfaceTest, AsciiPlyBadToken) {
  std::string ply = AsciiPly();
  ply.replace(ply.rfind("42.125"), 6, "4x");
  ExpectError(Write("bad.ply", ply), "line 14: '4x' is not a number");
}

TEST_F(SurfaceTest, PlyHeaderErrors) {
  ExpectError(Write("a.ply", "plx\nformat ascii 1.0\nend_header\n"), "not a PLY file");
  std::string ply = AsciiPly();
  ply.replace(ply.find("format ascii"), 12, "format binary");
  ExpectError(Write("b.ply", ply), "unknown PLY format 'binary'");
  ply = AsciiPly();
  ply.erase(ply.find("format ascii 1.0\n"), 17);
  ExpectError(Write("c.ply", ply), "header has no format line");
  ply = AsciiPly();
  ply.replace(ply.find("element vertex 3"), 16, "element vertex -3");
  ExpectError(Write("d.ply", ply), "bad count '-3' for element 'vertex'");
  ply = AsciiPly();
  ply.replace(ply.find("element vertex"), 14, "element point");
  ExpectError(Write("e.ply", ply), "no vertex element");
  ExpectError(Write("f.ply", AsciiPly("", "bogus line\n")),
              "line 12: unknown header keyword 'bogus'");
  ply = AsciiPly();
  ply.erase(ply.find("end_header\n"), 11);
  ExpectError(Write("g.ply", ply), "no end_header line");
  ply = AsciiPly();
  ply.replace(ply.find("double ny"), 6, "float16");
  ExpectError(Write("h.ply", ply), "line 10: unknown property type 'float16'");
  ply = AsciiPly("element face 0\nproperty list float int vertex_indices\n");
  ExpectError(Write("i.ply", ply), "line 6: list length type 'float' is not an integer type");
}

// ---------------------------------------------------------------------------------------------
// PCD

std::string PcdHeader(const std::string& fields, const std::string& sizes, const std::string& types,
                      const std::string& counts, int points, const std::string& data,
                      const std::string& viewpoint = "0 0 0 1 0 0 0") {
  std::string header = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + fields +
                       "\nSIZE " + sizes + "\nTYPE " + types + "\n";
  if (!counts.empty()) header += "COUNT " + counts + "\n";
  return header + "WIDTH " + std::to_string(points) + "\nHEIGHT 1\nVIEWPOINT " + viewpoint +
         "\nPOINTS " + std::to_string(points) + "\nDATA " + data + "\n";
}

const std::string kXyzNormals = "x y z normal_x normal_y normal_z";

TEST_F(SurfaceTest, AsciiPcdWithNormalsAndSkippedFields) {
  std::string pcd = PcdHeader("x y z rgb normal_x normal_y normal_z curvature", "4 4 4 4 8 8 8 4",
                              "F F F U F F F F", "1 1 1 1 1 1 1 1", 3, "ascii");
  const Eigen::Matrix3Xd p = SamplePoints(), n = SampleNormals();
  for (int i = 0; i < 3; ++i) {
    pcd += Exact(p(0, i)) + " " + Exact(p(1, i)) + " " + Exact(p(2, i)) + " 4278190080 " +
           Exact(n(0, i)) + " " + Exact(n(1, i)) + " " + Exact(n(2, i)) + " nan\n";
  }
  const Surface s = LoadSurface(Write("cloud.pcd", pcd));
  ExpectExact(s, p, n);
  ASSERT_TRUE(s.viewpoint);
  EXPECT_EQ(*s.viewpoint, Eigen::Vector3d::Zero());
  EXPECT_TRUE(s.viewpoint_is_default) << "0 0 0 1 0 0 0 is PCL's default";
  EXPECT_EQ(s.width, 0);
}

TEST_F(SurfaceTest, AsciiPcdWithoutNormals) {
  const std::string pcd = PcdHeader("x y z", "4 4 4", "F F F", "", 2, "ascii") + "1 2 3\n4 5 6\n";
  Eigen::Matrix3Xd points(3, 2);
  points << 1, 4, 2, 5, 3, 6;
  ExpectExact(LoadSurface(Write("cloud.pcd", pcd)), points, Eigen::Matrix3Xd());
}

TEST_F(SurfaceTest, AsciiPcdOldHeadersWithoutCountOrViewpoint) {
  const std::string pcd =
      "VERSION .5\nFIELDS normal_x normal_y normal_z x y z\nSIZE 4 4 4 4 4 4\n"
      "TYPE F F F F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n"
      "0 0 1 1 2 3\n\n1 0 0 -1 -2 -3\n";
  Eigen::Matrix3Xd points(3, 2), normals(3, 2);
  points << 1, -1, 2, -2, 3, -3;
  normals << 0, 1, 0, 0, 1, 0;
  const Surface s = LoadSurface(Write("old.pcd", pcd));
  ExpectExact(s, points, normals);
  // No VIEWPOINT line: PCL's default.
  ASSERT_TRUE(s.viewpoint);
  EXPECT_TRUE(s.viewpoint_is_default);
}

TEST_F(SurfaceTest, PcdViewpoint) {
  const std::string row = "1 2 3\n";
  const auto load = [&](const std::string& values) {
    return LoadSurface(
        Write("vp.pcd", PcdHeader("x y z", "4 4 4", "F F F", "", 1, "ascii", values) + row));
  };
  const auto viewpoint = [&](const std::string& values) { return load(values).viewpoint; };
  EXPECT_TRUE(load("0 0 0 1 0 0 0").viewpoint_is_default);
  EXPECT_TRUE(load("0.0 -0 0 1.0 0 0 0").viewpoint_is_default);
  EXPECT_FALSE(load("0 0 0 0 1 0 0").viewpoint_is_default);
  EXPECT_FALSE(load("1.5 -2 3 1 0 0 0").viewpoint_is_default);
  // A rotation at the origin (table_scene_mug_stereo_textured.pcd): the camera is at 0.
  ASSERT_TRUE(viewpoint("0 0 0 0 1 0 0"));
  EXPECT_EQ(*viewpoint("0 0 0 0 1 0 0"), Eigen::Vector3d::Zero());
  ASSERT_TRUE(viewpoint("1.5 -2 3 1 0 0 0"));
  EXPECT_EQ(*viewpoint("1.5 -2 3 1 0 0 0"), Eigen::Vector3d(1.5, -2, 3));
  ExpectError(Write("a.pcd", PcdHeader("x y z", "4 4 4", "F F F", "", 1, "ascii", "0 0 0") + row),
              "line 8: VIEWPOINT has 3 values, expected 7 (tx ty tz qw qx qy qz)");
  ExpectError(
      Write("b.pcd", PcdHeader("x y z", "4 4 4", "F F F", "", 1, "ascii", "0 0 q 1 0 0 0") + row),
      "VIEWPOINT value 'q' is not a finite number");
}

TEST_F(SurfaceTest, OrganisedPcdKeepsWidthAndHeight) {
  std::string pcd = PcdHeader("x y z", "4 4 4", "F F F", "", 6, "ascii");
  pcd.replace(pcd.find("WIDTH 6\nHEIGHT 1"), 16, "WIDTH 3\nHEIGHT 2");
  for (int i = 0; i < 6; ++i) pcd += std::to_string(i) + " nan 0\n";
  const Surface s = LoadSurface(Write("organised.pcd", pcd));
  EXPECT_EQ(s.width, 3);
  EXPECT_EQ(s.height, 2);
  ASSERT_EQ(s.points.cols(), 6);
  EXPECT_EQ(s.points(0, 5), 5);
  EXPECT_TRUE(std::isnan(s.points(1, 5)));
}

// Rows of x (F4), y (F8), z (F4), 4 bytes of padding, normal_x (F4), a 3-float descriptor,
// normal_y (F4), an I2, normal_z (F8) and curvature.
struct MixedPcd {
  std::string header_fields = "x y z _ normal_x fpfh normal_y label normal_z curvature";
  std::string sizes = "4 8 4 1 4 4 4 2 8 4";
  std::string types = "F F F U F F F I F F";
  std::string counts = "1 1 1 4 1 3 1 1 1 1";
  Eigen::Matrix3Xd points = AsFloat(SamplePoints());
  Eigen::Matrix3Xd normals = AsFloat(SampleNormals());
  MixedPcd() {
    points.row(1) = SamplePoints().row(1);
    normals.row(2) = SampleNormals().row(2);
  }
  // The bytes of field `f` of point `i`.
  std::string FieldBytes(int f, int i) const {
    std::string out;
    const Eigen::Matrix3Xd p = SamplePoints(), n = SampleNormals();
    switch (f) {
      case 0:
        Append<float>(&out, static_cast<float>(p(0, i)));
        break;
      case 1:
        Append<double>(&out, p(1, i));
        break;
      case 2:
        Append<float>(&out, static_cast<float>(p(2, i)));
        break;
      case 3:
        out.append(4, '\xff');
        break;
      case 4:
        Append<float>(&out, static_cast<float>(n(0, i)));
        break;
      case 5:
        for (int k = 0; k < 3; ++k) Append<float>(&out, 9.0f);
        break;
      case 6:
        Append<float>(&out, static_cast<float>(n(1, i)));
        break;
      case 7:
        Append<int16_t>(&out, static_cast<int16_t>(-i));
        break;
      case 8:
        Append<double>(&out, n(2, i));
        break;
      default:
        Append<float>(&out, 0.01f);
        break;
    }
    return out;
  }
  static constexpr int kFields = 10;
  static constexpr int kPointBytes = 4 + 8 + 4 + 4 + 4 + 12 + 4 + 2 + 8 + 4;
  std::string Header(const std::string& data) const {
    return PcdHeader(header_fields, sizes, types, counts, 3, data);
  }
  std::string RowMajor() const {
    std::string out;
    for (int i = 0; i < 3; ++i) {
      for (int f = 0; f < kFields; ++f) out += FieldBytes(f, i);
    }
    return out;
  }
  std::string FieldMajor() const {
    std::string out;
    for (int f = 0; f < kFields; ++f) {
      for (int i = 0; i < 3; ++i) out += FieldBytes(f, i);
    }
    return out;
  }
};

TEST_F(SurfaceTest, BinaryPcdWithPaddingAndMultiValueFields) {
  const MixedPcd pcd;
  ExpectExact(LoadSurface(Write("cloud.pcd", pcd.Header("binary") + pcd.RowMajor())), pcd.points,
              pcd.normals);
  // Bytes after the data are ignored, as PCL does (its own files carry some).
  ExpectExact(LoadSurface(Write("tail.pcd", pcd.Header("binary") + pcd.RowMajor() + "xyz")),
              pcd.points, pcd.normals);
}

// liblzf's format with literal runs only (at most 32 bytes each): valid input for any LZF
// decompressor, though it does not compress.
std::string LzfLiterals(const std::string& data) {
  std::string out;
  for (size_t pos = 0; pos < data.size(); pos += 32) {
    const size_t run = std::min<size_t>(32, data.size() - pos);
    out += static_cast<char>(run - 1);
    out += data.substr(pos, run);
  }
  return out;
}

// A back reference: copy `length` (>= 3) bytes starting `offset` (1 .. 8192) bytes back.
std::string LzfBackReference(size_t length, size_t offset) {
  std::string out;
  const size_t stored = length - 2, back = offset - 1;
  if (stored < 7) {
    out += static_cast<char>((stored << 5) | (back >> 8));
  } else {
    out += static_cast<char>((7 << 5) | (back >> 8));
    out += static_cast<char>(stored - 7);
  }
  out += static_cast<char>(back & 0xff);
  return out;
}

std::string Compressed(const std::string& header, const std::string& lzf, size_t uncompressed) {
  std::string pcd = header;
  Append<uint32_t>(&pcd, static_cast<uint32_t>(lzf.size()));
  Append<uint32_t>(&pcd, static_cast<uint32_t>(uncompressed));
  return pcd + lzf;
}

TEST_F(SurfaceTest, BinaryCompressedPcdIsFieldMajor) {
  const MixedPcd pcd;
  const std::string data = pcd.FieldMajor();
  ASSERT_EQ(data.size(), 3u * MixedPcd::kPointBytes);
  ExpectExact(LoadSurface(Write("c.pcd", Compressed(pcd.Header("binary_compressed"),
                                                    LzfLiterals(data), data.size()))),
              pcd.points, pcd.normals);
}

TEST_F(SurfaceTest, BinaryCompressedPcdWithBackReferences) {
  // 20 points: x all 1.5 (one float, then a long overlapping reference of 76 bytes), y all -2
  // (a short reference of 8 bytes, then one of 68 reaching 4 bytes back), z = i.
  constexpr int kPoints = 20;
  std::string x, y, z;
  Append<float>(&x, 1.5f);
  Append<float>(&y, -2.0f);
  for (int i = 0; i < kPoints; ++i) Append<float>(&z, static_cast<float>(i));
  std::string lzf = LzfLiterals(x) + LzfBackReference(76, 4) + LzfLiterals(y) +
                    LzfBackReference(8, 4) + LzfBackReference(68, 12) + LzfLiterals(z);
  ASSERT_EQ(LzfBackReference(76, 4).size(), 3u);  // the long form
  ASSERT_EQ(LzfBackReference(8, 4).size(), 2u);   // the short form
  const std::string header =
      PcdHeader("x y z", "4 4 4", "F F F", "1 1 1", kPoints, "binary_compressed");
  const Surface s = LoadSurface(Write("refs.pcd", Compressed(header, lzf, 12 * kPoints)));
  ASSERT_EQ(s.points.cols(), kPoints);
  EXPECT_EQ(s.normals.cols(), 0);
  for (int i = 0; i < kPoints; ++i) {
    EXPECT_EQ(s.points.col(i), Eigen::Vector3d(1.5, -2, i)) << i;
  }
}

TEST_F(SurfaceTest, BinaryCompressedPcdLyingSizes) {
  const std::string header = PcdHeader("x y z", "4 4 4", "F F F", "", 2, "binary_compressed");
  std::string data;
  for (int i = 0; i < 6; ++i) Append<float>(&data, static_cast<float>(i));
  const std::string lzf = LzfLiterals(data);
  ASSERT_NO_THROW(LoadSurface(Write("ok.pcd", Compressed(header, lzf, 24))));
  ExpectError(Write("a.pcd", header + "abc"),
              "truncated: binary_compressed data needs 8 bytes of sizes, 3 present");
  std::string big = header;
  Append<uint32_t>(&big, 1000);
  Append<uint32_t>(&big, 24);
  ExpectError(Write("b.pcd", big + lzf),
              "compressed size 1000 is larger than the 25 bytes present after the sizes");
  ExpectError(Write("c.pcd", Compressed(header, lzf, 28)),
              "uncompressed size 28 does not match 24 (2 points x 12 bytes)");
  ExpectError(Write("d.pcd", Compressed(header, LzfLiterals(data.substr(0, 20)), 24)),
              "LZF data decompresses to 20 bytes, the header declares 24");
  ExpectError(Write("e.pcd", Compressed(header, LzfLiterals(data + "more"), 24)),
              "corrupt LZF data at byte 0 of the compressed block: output exceeds the declared 24 "
              "bytes");
  ExpectError(Write("f.pcd", Compressed(header, LzfLiterals("abc") + LzfBackReference(21, 4), 24)),
              "corrupt LZF data at byte 4 of the compressed block: back reference 4 bytes back, "
              "only 3 written");
  ExpectError(Write("g.pcd", Compressed(header, LzfLiterals("abcd") + LzfBackReference(30, 4), 24)),
              "at byte 5 of the compressed block: output exceeds the declared 24 bytes");
  std::string cut = LzfLiterals(data);
  cut.pop_back();
  ExpectError(Write("h.pcd", Compressed(header, cut, 24)),
              "corrupt LZF data at byte 0 of the compressed block: literal run of 24 bytes passes "
              "the end of the input");
  ExpectError(Write("i.pcd", Compressed(header, LzfLiterals("abcd") + "\xe0", 24)),
              "at byte 5 of the compressed block: back reference passes the end of the input");
}

TEST_F(SurfaceTest, BinaryPcdShorterThanDeclared) {
  std::string pcd =
      PcdHeader(kXyzNormals, "4 4 4 4 4 4", "F F F F F F", "1 1 1 1 1 1", 2, "binary");
  for (int i = 0; i < 11; ++i) Append<float>(&pcd, 1.0f);
  ExpectError(Write("cloud.pcd", pcd),
              "binary data has 44 bytes, expected 48 (2 points x 24 bytes)");
}

TEST_F(SurfaceTest, PcdHeaderErrors) {
  const std::string row = "1 2 3 0 0 1\n";
  ExpectError(
      Write("milk.pcd", PcdHeader(kXyzNormals, "4 4 4 2 4 4", "F F F F F F", "", 1, "ascii") + row),
      "milk.pcd: field normal_x has 2 bytes, expected 4 or 8");
  ExpectError(
      Write("a.pcd", PcdHeader(kXyzNormals, "4 4 4 4 4 4", "F F I F F F", "", 1, "ascii") + row),
      "field z has TYPE I, expected F");
  ExpectError(
      Write("b.pcd", PcdHeader(kXyzNormals, "4 4 4 4 4 4", "F F F F F Q", "", 1, "ascii") + row),
      "field normal_z has unknown TYPE 'Q'");
  ExpectError(
      Write("c.pcd", PcdHeader(kXyzNormals, "4 4 4 4 4", "F F F F F F", "", 1, "ascii") + row),
      "SIZE has 5 entries for 6 FIELDS");
  ExpectError(
      Write("c2.pcd", PcdHeader(kXyzNormals, "4 4 4 4 4 4", "F F F F F F F", "", 1, "ascii") + row),
      "TYPE has 7 entries for 6 FIELDS");
  ExpectError(Write("c3.pcd",
                    PcdHeader(kXyzNormals, "4 4 4 4 4 4", "F F F F F F", "1 1", 1, "ascii") + row),
              "COUNT has 2 entries for 6 FIELDS");
  ExpectError(Write("d.pcd", PcdHeader(kXyzNormals, "4 4 4 4 4 4", "F F F F F F", "1 1 3 1 1 1", 1,
                                       "ascii") +
                                 "1 2 3 3 3 0 0 1\n"),
              "field z has COUNT 3, expected 1");
  ExpectError(
      Write("e.pcd", PcdHeader(kXyzNormals, "4 4 4 4 4 4", "F F F F F F", "", 1, "text") + row),
      "unknown DATA encoding 'text'");
  std::string pcd =
      PcdHeader(kXyzNormals, "4 4 4 4 4 4", "F F F F F F", "", 2, "ascii") + row + row;
  pcd.replace(pcd.find("POINTS 2"), 8, "POINTS 3");
  ExpectError(Write("f.pcd", pcd), "POINTS 3 does not match WIDTH*HEIGHT = 2*1");
  pcd = PcdHeader(kXyzNormals, "4 4 4 4 4 4", "F F F F F F", "", 2, "ascii") + row;
  pcd.erase(pcd.find("DATA"));
  ExpectError(Write("g.pcd", pcd), "no DATA line");
  ExpectError(Write("h.pcd", PcdHeader(kXyzNormals, "4 4 4 4 4 4", "F F F F F F", "", 0, "ascii")),
              "zero points");
  ExpectError(Write("i.pcd",
                    PcdHeader("x y z normal_x normal_y", "4 4 4 4 4", "F F F F F", "", 1, "ascii") +
                        "1 2 3 0 0\n"),
              "incomplete normals (fields normal_z missing)");
  ExpectError(Write("j.pcd", PcdHeader("x z", "4 4", "F F", "", 1, "ascii") + "1 2\n"),
              "no positions (fields y missing)");
  ExpectError(Write("k.pcd", PcdHeader("x y z x", "4 4 4 4", "F F F F", "", 1, "ascii") + "1 2\n"),
              "field x appears twice in FIELDS");
  ExpectError(Write("l.pcd", PcdHeader("x y z rgb", "4 4 4 0", "F F F U", "", 1, "ascii") + row),
              "field rgb has bad SIZE '0'");
  ExpectError(
      Write("m.pcd", PcdHeader("x y z rgb", "4 4 4 4", "F F F U", "1 1 1 x", 1, "ascii") + row),
      "field rgb has bad COUNT 'x'");
  pcd = PcdHeader("x y z", "4 4 4", "F F F", "", 1, "ascii") + "1 2 3\n";
  pcd.replace(pcd.find("VERSION"), 7, "VERSON");
  ExpectError(Write("n.pcd", pcd), "line 2: unknown header keyword 'VERSON'");
}

TEST_F(SurfaceTest, PcdSkippedFieldsMayHaveAnySizeAndCount) {
  std::string pcd = PcdHeader("x y z odd", "4 4 4 3", "F F F U", "1 1 1 5", 2, "binary");
  for (int i = 0; i < 2; ++i) {
    for (float v : {1.0f, 2.0f, 3.0f}) Append<float>(&pcd, v * static_cast<float>(i + 1));
    pcd.append(15, '\x7f');
  }
  const Surface s = LoadSurface(Write("odd.pcd", pcd));
  ASSERT_EQ(s.points.cols(), 2);
  EXPECT_EQ(s.points.col(1), Eigen::Vector3d(2, 4, 6));
}

TEST_F(SurfaceTest, AsciiPcdDataErrors) {
  const std::string header = PcdHeader(kXyzNormals, "4 4 4 4 4 4", "F F F F F F", "", 2, "ascii");
  ExpectError(Write("a.pcd", header + "1 2 3 0 0 1\n"), "truncated: only 1 of 2 points present");
  ExpectError(Write("b.pcd", header + "1 2 3 0 0 1\n1 2 3 0 0\n"),
              "line 12 has 5 values, expected 6");
  ExpectError(Write("c.pcd", header + "1 2 3 0 0 1\n1 2 3 0 z 1\n"),
              "line 12: 'z' is not a number (field normal_y)");
  ExpectError(Write("d.pcd", header + "1 2 3 0 0 1\n1 2 3 0 0 1\n1 2 3 0 0 1\n"),
              "line 13: more data than the 2 points");
  ExpectError(
      Write("e.pcd", PcdHeader(kXyzNormals, "4 4 4 4 4 4", "F F F F F F", "", 1000000, "ascii") +
                         "1 2 3 0 0 1\n"),
      "truncated: only 1 of 1000000 points present");
}

// ---------------------------------------------------------------------------------------------
// OBJ

TEST_F(SurfaceTest, ObjAllFaceFormsNegativeIndicesAndPolygons) {
  const std::string obj =
      "# a comment\nmtllib x.mtl\no thing\nv 0 0 0\nv 1 0 0\nv 1 1 0 1.0\nv 0 1 0 0.5 0.5 0.5\n"
      "vt 0 0\nvt 1 1\ng group\nusemtl m\ns off\n"
      "f 1 2 3\nf 1/1 3/2 4/1\nf 1//1 2//1 3//1\nf -4/1/1 -2/2/1 -1/1/1\n"
      "f 1 2 3 4  # quad\nl 1 2\nvn 0 0 1\n";
  const Surface s = LoadSurface(Write("m.obj", obj));
  Eigen::Matrix3Xd points(3, 4);
  points << 0, 1, 1, 0, 0, 0, 1, 1, 0, 0, 0, 0;
  ExpectExact(s, points, Eigen::Matrix3Xd());
  EXPECT_EQ(s.triangles,
            Triangles({{0, 1, 2}, {0, 2, 3}, {0, 1, 2}, {0, 2, 3}, {0, 1, 2}, {0, 2, 3}}));
}

TEST_F(SurfaceTest, ObjPerVertexNormalsWhenFacesAgree) {
  const std::string vertices = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
  const std::string normals = "vn 0 0 -1\nvn 1 0 0\nvn 0 1 0\nvn 0 0 1\nvn 0 0 1\n";
  Eigen::Matrix3Xd expected(3, 4);
  expected << 0, 1, 0, 0, 0, 0, 1, 0, -1, 0, 0, 1;
  // Vertex 4 uses vn 4 and vn 5, different indices with the same value: agreement.
  const Surface s = LoadSurface(Write(
      "a.obj", vertices + normals + "f 1//1 2//2 3//3\nf 1//1 2//2 4//4\nf 2/1/2 3/1/3 4/1/5\n"));
  EXPECT_TRUE(SameBits(s.normals, expected)) << s.normals;
  EXPECT_EQ(s.triangles.size(), 3u);
  // One vertex with two different normals: none.
  EXPECT_EQ(LoadSurface(Write("b.obj", vertices + normals + "f 1//1 2//2 3//3\nf 1//2 2//2 4//4\n"))
                .normals.cols(),
            0);
  // One corner without a normal: none.
  EXPECT_EQ(LoadSurface(Write("c.obj", vertices + normals + "f 1//1 2//2 3//3\nf 1 2//2 4//4\n"))
                .normals.cols(),
            0);
  // Vertex 4 used by no face: none.
  EXPECT_EQ(LoadSurface(Write("d.obj", vertices + normals + "f 1//1 2//2 3//3\n")).normals.cols(),
            0);
  // No faces, one vn per v: those.
  const Surface cloud = LoadSurface(Write("e.obj", vertices + "vn 0 0 -1\nvn 1 0 0\nvn 0 1 0\n"
                                                              "vn 0 0 1\n"));
  EXPECT_TRUE(SameBits(cloud.normals, expected)) << cloud.normals;
  EXPECT_TRUE(cloud.triangles.empty());
}

TEST_F(SurfaceTest, ObjErrors) {
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  ExpectError(Write("a.obj", v + "f 1 2 3\nf 1 2 9\n"),
              "line 5 (face 1): vertex index 9 out of range (3 vertices)");
  ExpectError(Write("b.obj", v + "f 1 0 2\n"), "line 4: vertex index 0 (OBJ indices start at 1)");
  ExpectError(Write("c.obj", v + "f -1 -2 -4\n"),
              "line 4: vertex index -4 out of range (3 defined before this line)");
  ExpectError(Write("d.obj", v + "vn 0 0 1\nf 1//1 2//2 3//1\n"),
              "line 5 (face 0): normal index 2 out of range (1 normals)");
  ExpectError(Write("e.obj", v + "f 1 2\n"), "line 4 (face 0) has 2 vertices, expected at least 3");
  ExpectError(Write("f.obj", "v 0 0\n"), "line 1: 'v' has 2 values, expected 3");
  ExpectError(Write("g.obj", "v 0 zero 0\n"), "line 1: 'zero' is not a number");
  ExpectError(Write("h.obj", v + "f 1 2 x\n"), "line 4: 'x' is not an index");
  ExpectError(Write("i.obj", v + "f 1/1/1/1 2 3\n"), "line 4: bad face vertex '1/1/1/1'");
  ExpectError(Write("j.obj", "# nothing\no empty\n"), "no vertices ('v' lines)");
}

TEST_F(SurfaceTest, ObjFaceBeforeItsVertices) {
  const Surface s = LoadSurface(Write("fwd.obj", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"));
  EXPECT_EQ(s.triangles, Triangles({{0, 1, 2}}));
}

// ---------------------------------------------------------------------------------------------
// STL

std::string BinaryStl(const std::string& header_text,
                      const std::vector<std::array<float, 9>>& triangles) {
  std::string stl = header_text;
  stl.resize(80, ' ');
  Append<uint32_t>(&stl, static_cast<uint32_t>(triangles.size()));
  for (const auto& t : triangles) {
    for (int k = 0; k < 3; ++k) Append<float>(&stl, 7.0f);  // a wrong normal: ignored
    for (const float v : t) Append<float>(&stl, v);
    Append<uint16_t>(&stl, 0);
  }
  return stl;
}

const std::vector<std::array<float, 9>> kTwoTriangles = {{0, 0, 0, 1, 0, 0, 0, 1, 0},
                                                         {1, 0, 0, 1, 1, 0.5f, 0, 1, 0}};

TEST_F(SurfaceTest, BinaryStlMergesBitwiseEqualVertices) {
  for (const std::string header : {"binary stl", "solid looks like ascii"}) {
    SCOPED_TRACE(header);
    const Surface s = LoadSurface(Write("b.STL", BinaryStl(header, kTwoTriangles)));
    Eigen::Matrix3Xd points(3, 4);
    points << 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0.5;
    ExpectExact(s, points, Eigen::Matrix3Xd());
    EXPECT_EQ(s.triangles, Triangles({{0, 1, 2}, {1, 3, 2}}));
  }
  // -0.0 and 0.0 are different bits: not merged.
  const Surface signed_zero = LoadSurface(Write(
      "z.stl", BinaryStl("x", {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {-0.0f, 0, 0, 1, 0, 0, 0, 1, 0}})));
  EXPECT_EQ(signed_zero.points.cols(), 4);
}

TEST_F(SurfaceTest, AsciiStl) {
  const std::string stl =
      "solid two triangles\r\n  facet normal 0 0 1\r\n    outer loop\r\n      vertex 0 0 0\r\n"
      "      vertex 1 0 0\r\n      vertex 0 1 0\r\n    endloop\r\n  endfacet\r\n"
      "endsolid two triangles\r\nsolid second\nfacet normal nan nan nan\nouter loop\n"
      "vertex 1 0 0\nvertex 1 1 0.5\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n";
  const Surface s = LoadSurface(Write("a.stl", stl));
  Eigen::Matrix3Xd points(3, 4);
  points << 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0.5;
  ExpectExact(s, points, Eigen::Matrix3Xd());
  EXPECT_EQ(s.triangles, Triangles({{0, 1, 2}, {1, 3, 2}}));
}

TEST_F(SurfaceTest, StlErrors) {
  const std::string stl = BinaryStl("solid", kTwoTriangles);
  ExpectError(Write("a.stl", stl.substr(0, stl.size() - 40)),
              "truncated: 2 triangles declared, 100 bytes expected after the header, 60 present");
  std::string lying = BinaryStl("box", kTwoTriangles);
  lying[80] = 12;
  ExpectError(Write("box.stl", lying),
              "box.stl: truncated: 12 triangles declared, 600 bytes expected after the header, "
              "100 present");
  ExpectError(Write("b.stl", BinaryStl("box", kTwoTriangles) + "extra"),
              "binary STL: 2 triangles declared, 100 bytes expected after the header, 105 present");
  ExpectError(Write("c.stl", std::string(30, '\x01')),
              "neither ASCII nor binary STL: 30 bytes, a binary STL has at least 84");
  ExpectError(Write("d.stl", BinaryStl("empty", {})), "binary STL with 0 triangles");
  const std::string ascii =
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nendsolid t\n";
  ExpectError(Write("e.stl", ascii.substr(0, ascii.find("endloop"))),
              "truncated: file ends inside a facet (line 6)");
  ExpectError(Write("f.stl", ascii.substr(0, ascii.find("endsolid"))),
              "truncated: file ends before 'endsolid' (line 8)");
  std::string bad = ascii;
  bad.replace(bad.find("outer loop"), 10, "inner loop");
  ExpectError(Write("g.stl", bad), "line 3: expected 'outer loop', found 'inner'");
  bad = ascii;
  bad.replace(bad.find("vertex 1 0 0"), 12, "vertex 1 0 y");
  ExpectError(Write("h.stl", bad), "line 5: 'y' is not a number");
  bad = ascii;
  bad.replace(bad.find("vertex 1 0 0"), 12, "vertex 1 0");
  ExpectError(Write("i.stl", bad), "line 5: 'vertex' has 2 values, expected 3");
  ExpectError(Write("j.stl", "solid x\nendsolid x\n"), "ASCII STL with no facets");
  bad = ascii;
  bad.erase(bad.find("vertex 0 1 0"), 13);
  ExpectError(Write("k.stl", bad), "line 6 (facet 0) has 2 vertices, expected at least 3");
}

// ---------------------------------------------------------------------------------------------
// OFF

TEST_F(SurfaceTest, OffWithCommentsPolygonsAndColours) {
  const std::string off =
      "OFF\n# a square and a triangle\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0  # four\n\n0.5 0.5 1\n"
      "4 0 1 2 3 255 0 0\n3 0 1 4\n";
  const Surface s = LoadSurface(Write("a.off", off));
  ASSERT_EQ(s.points.cols(), 5);
  EXPECT_EQ(s.points.col(4), Eigen::Vector3d(0.5, 0.5, 1));
  EXPECT_EQ(s.normals.cols(), 0);
  EXPECT_EQ(s.triangles, Triangles({{0, 1, 2}, {0, 2, 3}, {0, 1, 4}}));
}

TEST_F(SurfaceTest, NoffCountsOnTheHeaderLine) {
  for (const std::string header : {"NOFF 3 1 0", "NOFF3 1 0"}) {
    SCOPED_TRACE(header);
    const Surface s = LoadSurface(
        Write("n.off", header + "\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0.6 0 0.8\n3 0 1 2\n"));
    ASSERT_EQ(s.normals.cols(), 3);
    EXPECT_EQ(s.normals.col(2), Eigen::Vector3d(0.6, 0, 0.8));
    EXPECT_EQ(s.triangles, Triangles({{0, 1, 2}}));
  }
  const Surface glued = LoadSurface(Write("g.off", "OFF3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
  EXPECT_EQ(glued.points.cols(), 3);
}

TEST_F(SurfaceTest, OffErrors) {
  const std::string v = "0 0 0\n1 0 0\n0 1 0\n";
  ExpectError(Write("a.off", "OFF\n3 2 0\n" + v + "3 0 1 2\n3 0 1 3\n"),
              "line 7 (face 1): vertex index 3 out of range (3 vertices)");
  ExpectError(Write("b.off", "OFF\n4 1 0\n" + v), "truncated: only 3 of 4 vertices present");
  ExpectError(Write("c.off", "OFF\n3 3 0\n" + v + "3 0 1 2\n"),
              "truncated: only 1 of 3 faces present");
  ExpectError(Write("d.off", "COFF\n3 1 0\n"),
              "unsupported OFF variant 'COFF' (expected OFF or NOFF)");
  ExpectError(Write("e.off", "PLY\n"), "not an OFF file");
  ExpectError(Write("f.off", "OFF\n3 x 0\n"),
              "line 2: expected the counts 'nv nf ne', found '3 x 0'");
  ExpectError(Write("g.off", "OFF\n3 1 0\n" + v + "4 0 1 2\n"),
              "line 6 (face 0) declares 4 vertices, lists 3 values");
  ExpectError(Write("h.off", "OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n"),
              "line 4 has 2 values, expected 3 (x y z)");
  ExpectError(Write("i.off", "NOFF\n3 1 0\n" + v + "3 0 1 2\n"),
              "line 3 has 3 values, expected 6 (x y z nx ny nz)");
  ExpectError(Write("j.off", "OFF\n0 0 0\n"), "no vertices (nv is 0)");
  ExpectError(Write("k.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 a\n3 0 1 2\n"),
              "line 5: 'a' is not a number");
  ExpectError(Write("l.off", "OFF\n3 1 0\n" + v + "3 0 1 2.5\n"),
              "line 6 (face 0): '2.5' is not an index");
  ExpectError(Write("m.off", "OFF\n1000000000000 1 0\n" + v),
              "truncated: only 3 of 1000000000000 vertices present");
}

// ---------------------------------------------------------------------------------------------
// XYZ

TEST_F(SurfaceTest, XyzSixColumnsWithCommentsCommasAndOtherExtensions) {
  const Eigen::Matrix3Xd p = SamplePoints(), n = SampleNormals();
  const std::string xyz = "# x y z nx ny nz\n\n" + AsciiRow(p, n, 0) + "\n   \n" +
                          AsciiRow(p, n, 1, ", ") + "\r\n#another comment\n" +
                          AsciiRow(p, n, 2, ",") + "\t";
  for (const std::string name : {"pts.xyz", "pts.txt", "pts.pts", "PTS.XYZ"}) {
    SCOPED_TRACE(name);
    ExpectExact(LoadSurface(Write(name, xyz)), p, n);
  }
}

TEST_F(SurfaceTest, XyzThreeColumns) {
  const Eigen::Matrix3Xd p = SamplePoints();
  const std::string xyz = "\xEF\xBB\xBF" + AsciiRow(p, Eigen::Matrix3Xd(), 0) + "\n" +
                          AsciiRow(p, Eigen::Matrix3Xd(), 1, ",") + "\n" +
                          AsciiRow(p, Eigen::Matrix3Xd(), 2, " ,\t") + "\n";
  ExpectExact(LoadSurface(Write("three.xyz", xyz)), p, Eigen::Matrix3Xd());
}

TEST_F(SurfaceTest, XyzPassesNanAndInfThrough) {
  const Surface s = LoadSurface(Write("nan.xyz", "nan -inf +2\n"));
  EXPECT_TRUE(std::isnan(s.points(0, 0)));
  EXPECT_EQ(s.points(1, 0), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.points(2, 0), 2);
}

TEST_F(SurfaceTest, XyzErrors) {
  ExpectError(Write("pts.xyz", "# header\n1 2 3\n\n1 2 3\n1 2 3\n1 2 3\n1 2 3 0\n"),
              "pts.xyz: line 7 has 4 columns, expected 3 or 6");
  ExpectError(Write("mixed.xyz", "1 2 3\n1 2 3 0 0 1\n"), "line 2 has 6 columns, line 1 has 3");
  ExpectError(Write("bad.xyz", "1 2 3 0 0 1\n1 2 abc 0 0 1\n"), "line 2: 'abc' is not a number");
  ExpectError(Write("plus.xyz", "1 2 3 0 0 +-1\n"), "line 1: '+-1' is not a number");
  ExpectError(Write("none.xyz", "# only a comment\n\n"), "no points");
}

// ---------------------------------------------------------------------------------------------
// Robustness: whatever the bytes, an error naming the file or a valid surface.

TEST_F(SurfaceTest, EveryPrefixOfABinaryFileIsAnErrorNotACrash) {
  const MixedPcd mixed;
  const std::string data = mixed.FieldMajor();
  const std::string compressed =
      Compressed(mixed.Header("binary_compressed"), LzfLiterals(data), data.size());
  const std::pair<std::string, std::string> files[] = {
      {"prefix.ply", BinaryPly<double>(true, "double", true, false)},
      {"prefix2.ply", BinaryPly<float>(false, "float", false, true)},
      {"prefix.pcd", mixed.Header("binary") + mixed.RowMajor()},
      {"prefix_c.pcd", compressed},
      {"prefix.stl", BinaryStl("solid", kTwoTriangles)},
  };
  for (const auto& [name, contents] : files) {
    SCOPED_TRACE(name);
    ASSERT_NO_THROW(LoadSurface(Write(name, contents)));
    for (size_t size = 1; size < contents.size(); ++size) {
      ExpectError(Write(name, contents.substr(0, size)), "");
    }
  }
}

TEST_F(SurfaceTest, CorruptedBytesNeverCrash) {
  const MixedPcd mixed;
  const std::string data = mixed.FieldMajor();
  const std::pair<std::string, std::string> files[] = {
      {"corrupt.ply", BinaryPly<float>(false, "float", true, true)},
      {"corrupt_ascii.ply",
       AsciiPly("element face 1\nproperty list uchar int vertex_indices\n", "", "3 0 1 2\n")},
      {"corrupt.pcd", mixed.Header("binary") + mixed.RowMajor()},
      {"corrupt_c.pcd", Compressed(mixed.Header("binary_compressed"),
                                   LzfLiterals(data.substr(0, 40)) + LzfBackReference(50, 40) +
                                       LzfLiterals(data.substr(90)),
                                   data.size())},
      {"corrupt.stl", BinaryStl("solid", kTwoTriangles)},
      {"corrupt.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 -1//1\n"},
      {"corrupt.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"},
  };
  std::mt19937 rng(12345);
  for (const auto& [name, contents] : files) {
    SCOPED_TRACE(name);
    ASSERT_NO_THROW(LoadSurface(Write(name, contents)));
    for (int trial = 0; trial < 300; ++trial) {
      std::string corrupted = contents;
      for (int k = 0; k < 3; ++k) {
        corrupted[rng() % corrupted.size()] = static_cast<char>(rng() % 256);
      }
      ExpectThrowsOrReads(Write(name, corrupted));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The real files in ../shared/data, when present.

std::string SharedData(const std::string& relative) {
  return std::string(FCGRASP_SHARED_DATA_DIR) + "/" + relative;
}

#define SKIP_UNLESS_PRESENT(path)                                                        \
  if (!std::filesystem::exists(path)) {                                                  \
    GTEST_SKIP() << path << " is absent (shared data directory " FCGRASP_SHARED_DATA_DIR \
                 << " not installed)";                                                   \
  }

Eigen::Vector3d FiniteExtent(const Eigen::Matrix3Xd& points, int* finite) {
  Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d high = -low;
  *finite = 0;
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    if (!points.col(i).allFinite()) continue;
    ++*finite;
    low = low.cwiseMin(points.col(i));
    high = high.cwiseMax(points.col(i));
  }
  return high - low;
}

TEST(SharedDataTest, MilkPcdBinaryCompressed) {
  const std::string path = SharedData("scans/milk.pcd");
  SKIP_UNLESS_PRESENT(path);
  const Surface s = LoadSurface(path);
  EXPECT_EQ(s.points.cols(), 13704);
  EXPECT_EQ(s.normals.cols(), 0);
  EXPECT_TRUE(s.triangles.empty());
  ASSERT_TRUE(s.viewpoint);
  EXPECT_TRUE(s.viewpoint_is_default);
  EXPECT_EQ(s.width, 0);
  int finite = 0;
  const Eigen::Vector3d extent = FiniteExtent(s.points, &finite);
  EXPECT_EQ(finite, 13704);
  // The bounding box in scans/PROVENANCE.txt, to its 4 digits.
  EXPECT_NEAR(extent.x(), 0.1539, 1e-4);
  EXPECT_NEAR(extent.y(), 0.2521, 1e-4);
  EXPECT_NEAR(extent.z(), 0.177, 1e-4);
}

TEST(SharedDataTest, TableSceneOrganisedWithRotatedViewpoint) {
  const std::string path = SharedData("scans/table_scene_mug_stereo_textured.pcd");
  SKIP_UNLESS_PRESENT(path);
  const Surface s = LoadSurface(path);
  EXPECT_EQ(s.points.cols(), 307200);
  EXPECT_EQ(s.width, 640);
  EXPECT_EQ(s.height, 480);
  ASSERT_TRUE(s.viewpoint);
  EXPECT_EQ(*s.viewpoint, Eigen::Vector3d::Zero());
  EXPECT_FALSE(s.viewpoint_is_default);
  int finite = 0;
  const Eigen::Vector3d extent = FiniteExtent(s.points, &finite);
  EXPECT_EQ(finite, 209280);
  EXPECT_NEAR(extent.x(), 1.172, 1e-3);
  EXPECT_NEAR(extent.y(), 0.69, 1e-4);
  EXPECT_NEAR(extent.z(), 1.903, 1e-3);
}

TEST(SharedDataTest, Bun0PcdWithNormals) {
  const std::string path = SharedData("scans/bun0.pcd");
  SKIP_UNLESS_PRESENT(path);
  const Surface s = LoadSurface(path);
  EXPECT_EQ(s.points.cols(), 397);
  ASSERT_EQ(s.normals.cols(), 397);
  EXPECT_TRUE(s.viewpoint_is_default);
  for (Eigen::Index i = 0; i < s.normals.cols(); ++i) {
    EXPECT_NEAR(s.normals.col(i).norm(), 1.0, 1e-5) << i;
  }
  int finite = 0;
  const Eigen::Vector3d extent = FiniteExtent(s.points, &finite);
  EXPECT_NEAR(extent.x(), 0.1535, 1e-4);
  EXPECT_NEAR(extent.y(), 0.1471, 1e-4);
  EXPECT_NEAR(extent.z(), 0.1128, 1e-4);
}

void ExpectValidMesh(const Surface& s) {
  for (const Eigen::Vector3i& t : s.triangles) {
    ASSERT_TRUE(t.minCoeff() >= 0 && t.maxCoeff() < s.points.cols()) << t.transpose();
  }
}

TEST(SharedDataTest, CrackerBoxPly) {
  const std::string path = SharedData("ycb/003_cracker_box.ply");
  SKIP_UNLESS_PRESENT(path);
  const Surface s = LoadSurface(path);
  EXPECT_EQ(s.points.cols(), 8194);
  EXPECT_EQ(s.normals.cols(), 0);
  EXPECT_EQ(s.triangles.size(), 16384u);
  ExpectValidMesh(s);
}

TEST(SharedDataTest, TumRabbitPlyWithNormals) {
  const std::string path = SharedData("meshes/tum_rabbit.ply");
  SKIP_UNLESS_PRESENT(path);
  const Surface s = LoadSurface(path);
  EXPECT_EQ(s.points.cols(), 10429);
  EXPECT_EQ(s.normals.cols(), 10429);
  EXPECT_EQ(s.triangles.size(), 20715u);
  ExpectValidMesh(s);
}

}  // namespace
}  // namespace fcgrasp::frontend
