#include "apps/point_file_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace fcgrasp::apps {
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
  for (int r = 0; r < 6; ++r) {
    if (r > 0) row += separator;
    row += Exact(r < 3 ? points(r, i) : normals(r - 3, i));
  }
  return row;
}

void ExpectExact(const PointSet& set, const Eigen::Matrix3Xd& points,
                 const Eigen::Matrix3Xd& normals) {
  ASSERT_EQ(set.points.cols(), points.cols());
  ASSERT_EQ(set.normals.cols(), normals.cols());
  EXPECT_TRUE((set.points.array() == points.array()).all()) << set.points << "\nvs\n" << points;
  EXPECT_TRUE((set.normals.array() == normals.array()).all()) << set.normals << "\nvs\n" << normals;
}

class PointFileReaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = ::testing::TempDir() + "point_file_reader_XXXXXX";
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
      ReadPointFile(path);
    } catch (const std::runtime_error& error) {
      message = error.what();
    }
    EXPECT_THAT(message, AllOf(HasSubstr(path + ": "), HasSubstr(problem), Not(HasSubstr("\n"))));
  }

  void ExpectThrowsOrReads(const std::string& path) {
    try {
      ReadPointFile(path);
    } catch (const std::runtime_error& error) {
      EXPECT_THAT(error.what(), HasSubstr(path));
    }
  }

  std::string dir_;
};

std::string AsciiPly(const std::string& before_vertex = "", const std::string& after_vertex = "",
                     const std::string& before_body = "", const std::string& after_body = "") {
  std::string ply = "ply\nformat ascii 1.0\ncomment made by hand\nobj_info test\n" + before_vertex +
                    "element vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
                    "property double nx\nproperty double ny\nproperty double nz\n" +
                    after_vertex + "end_header\n" + before_body;
  for (int i = 0; i < 3; ++i) ply += AsciiRow(SamplePoints(), SampleNormals(), i) + "\n";
  return ply + after_body;
}

TEST_F(PointFileReaderTest, AsciiPly) {
  ExpectExact(ReadPointFile(Write("mesh.ply", AsciiPly())), SamplePoints(), SampleNormals());
}

TEST_F(PointFileReaderTest, AsciiPlyWithCrlfAndUppercaseExtension) {
  std::string ply = AsciiPly();
  std::string crlf;
  for (char c : ply) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  ExpectExact(ReadPointFile(Write("mesh.PLY", crlf)), SamplePoints(), SampleNormals());
}

TEST_F(PointFileReaderTest, AsciiPlyWithFacesBeforeAndAfterVertices) {
  const std::string faces = "element face 2\nproperty list uchar int vertex_indices\n";
  const std::string face_rows = "3 0 1 2\n4 0 1 2 0\n";
  ExpectExact(ReadPointFile(Write("before.ply", AsciiPly(faces, "", face_rows))), SamplePoints(),
              SampleNormals());
  ExpectExact(ReadPointFile(Write("after.ply", AsciiPly("", faces, "", face_rows))), SamplePoints(),
              SampleNormals());
}

TEST_F(PointFileReaderTest, AsciiPlyPassesNanAndInfThrough) {
  const std::string path = Write("nan.ply",
                                 "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                                 "property float y\nproperty float z\nproperty float nx\n"
                                 "property float ny\nproperty float nz\nend_header\n"
                                 "nan -inf +1.5 inf NaN 0\n");
  const PointSet set = ReadPointFile(path);
  EXPECT_TRUE(std::isnan(set.points(0, 0)));
  EXPECT_EQ(set.points(1, 0), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(set.points(2, 0), 1.5);
  EXPECT_EQ(set.normals(0, 0), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(set.normals(1, 0)));
}

// A binary PLY whose vertex element has extra scalar and list properties, in shuffled order,
// optionally surrounded by face elements.
template <typename T>
std::string BinaryPly(bool big_endian, const std::string& type_name, bool face_before,
                      bool face_after) {
  const std::string format = big_endian ? "binary_big_endian" : "binary_little_endian";
  const std::string face_header = "element face 2\nproperty list uchar int vertex_indices\n";
  std::string ply = "ply\r\nformat " + format + " 1.0\ncomment shuffled\n";
  if (face_before) ply += face_header;
  ply += "element vertex 3\nproperty " + type_name + " nx\nproperty " + type_name +
         " x\nproperty uchar red\nproperty list uint8 float32 texcoords\nproperty " + type_name +
         " y\nproperty " + type_name + " ny\nproperty " + type_name + " z\nproperty " + type_name +
         " nz\nproperty short quality\n";
  if (face_after) ply += face_header;
  ply += "end_header\n";
  const auto faces = [&] {
    for (int f = 0; f < 2; ++f) {
      Append<uint8_t>(&ply, 3, big_endian);
      for (int32_t v = 0; v < 3; ++v) Append<int32_t>(&ply, v, big_endian);
    }
  };
  if (face_before) faces();
  const Eigen::Matrix3Xd p = SamplePoints(), n = SampleNormals();
  for (int i = 0; i < 3; ++i) {
    Append<T>(&ply, static_cast<T>(n(0, i)), big_endian);
    Append<T>(&ply, static_cast<T>(p(0, i)), big_endian);
    Append<uint8_t>(&ply, 200, big_endian);
    Append<uint8_t>(&ply, static_cast<uint8_t>(i), big_endian);  // list of i floats
    for (int k = 0; k < i; ++k) Append<float>(&ply, 0.5f, big_endian);
    Append<T>(&ply, static_cast<T>(p(1, i)), big_endian);
    Append<T>(&ply, static_cast<T>(n(1, i)), big_endian);
    Append<T>(&ply, static_cast<T>(p(2, i)), big_endian);
    Append<T>(&ply, static_cast<T>(n(2, i)), big_endian);
    Append<int16_t>(&ply, -7, big_endian);
  }
  if (face_after) faces();
  return ply;
}

TEST_F(PointFileReaderTest, BinaryPlyBothEndiannessesDoubleAndFloat) {
  for (const bool big_endian : {false, true}) {
    for (const bool face_before : {false, true}) {
      SCOPED_TRACE(::testing::Message()
                   << "big_endian " << big_endian << " face_before " << face_before);
      ExpectExact(ReadPointFile(Write(
                      "d.ply", BinaryPly<double>(big_endian, "double", face_before, !face_before))),
                  SamplePoints(), SampleNormals());
      ExpectExact(ReadPointFile(Write(
                      "f.ply", BinaryPly<float>(big_endian, "float32", face_before, !face_before))),
                  AsFloat(SamplePoints()), AsFloat(SampleNormals()));
    }
  }
}

TEST_F(PointFileReaderTest, BinaryPlyIntegerTypes) {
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
  const PointSet set = ReadPointFile(Write("ints.ply", ply));
  EXPECT_EQ(set.points(0, 0), -300);
  EXPECT_EQ(set.points(1, 0), 250);
  EXPECT_EQ(set.points(2, 0), -70000);
  EXPECT_EQ(set.normals(0, 0), -1);
  EXPECT_EQ(set.normals(1, 0), 4000000000.0);
  EXPECT_EQ(set.normals(2, 0), 65535);
}

TEST_F(PointFileReaderTest, AsciiPlyWithExtraAndListPropertiesInVertex) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty list uchar float tex\nproperty float z\n"
      "property float ny\nproperty uchar red\nproperty float y\nproperty float x\n"
      "property float nz\nproperty float nx\nend_header\n"
      "2 0.25 0.75 3 0.5 9 2 1 0 0\n"
      "0 -3 1 0 -2 -1 0.5 0\n";
  const PointSet set = ReadPointFile(Write("extra.ply", ply));
  Eigen::Matrix3Xd points(3, 2), normals(3, 2);
  points << 1, -1, 2, -2, 3, -3;
  normals << 0, 0, 0.5, 1, 0, 0.5;
  ExpectExact(set, points, normals);
}

std::string PcdHeader(const std::string& fields, const std::string& sizes, const std::string& types,
                      const std::string& counts, int points, const std::string& data) {
  std::string header = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + fields +
                       "\nSIZE " + sizes + "\nTYPE " + types + "\n";
  if (!counts.empty()) header += "COUNT " + counts + "\n";
  return header + "WIDTH " + std::to_string(points) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n" +
         "POINTS " + std::to_string(points) + "\nDATA " + data + "\n";
}

TEST_F(PointFileReaderTest, AsciiPcd) {
  std::string pcd = PcdHeader("x y z rgb normal_x normal_y normal_z curvature", "4 4 4 4 8 8 8 4",
                              "F F F U F F F F", "1 1 1 1 1 1 1 1", 3, "ascii");
  const Eigen::Matrix3Xd p = SamplePoints(), n = SampleNormals();
  for (int i = 0; i < 3; ++i) {
    pcd += Exact(p(0, i)) + " " + Exact(p(1, i)) + " " + Exact(p(2, i)) + " 4278190080 " +
           Exact(n(0, i)) + " " + Exact(n(1, i)) + " " + Exact(n(2, i)) + " nan\n";
  }
  ExpectExact(ReadPointFile(Write("cloud.pcd", pcd)), p, n);
}

TEST_F(PointFileReaderTest, AsciiPcdVersion5HeaderWithoutCount) {
  const std::string pcd =
      "VERSION .5\nFIELDS normal_x normal_y normal_z x y z\nSIZE 4 4 4 4 4 4\n"
      "TYPE F F F F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n"
      "0 0 1 1 2 3\n\n1 0 0 -1 -2 -3\n";
  Eigen::Matrix3Xd points(3, 2), normals(3, 2);
  points << 1, -1, 2, -2, 3, -3;
  normals << 0, 1, 0, 0, 1, 0;
  ExpectExact(ReadPointFile(Write("old.pcd", pcd)), points, normals);
}

TEST_F(PointFileReaderTest, BinaryPcdWithPaddingAndMultiValueField) {
  std::string pcd =
      PcdHeader("x y z _ normal_x fpfh normal_y normal_z curvature", "4 8 4 1 4 4 4 2 4",
                "F F F U F F F I F", "1 1 1 4 1 3 1 1 1", 3, "binary");
  const Eigen::Matrix3Xd p = SamplePoints(), n = SampleNormals();
  Eigen::Matrix3Xd points = AsFloat(p), normals = AsFloat(n);
  points.row(1) = p.row(1);
  for (int i = 0; i < 3; ++i) {
    Append<float>(&pcd, static_cast<float>(p(0, i)));
    Append<double>(&pcd, p(1, i));
    Append<float>(&pcd, static_cast<float>(p(2, i)));
    pcd.append(4, '\xff');
    Append<float>(&pcd, static_cast<float>(n(0, i)));
    for (int k = 0; k < 3; ++k) Append<float>(&pcd, 9.0f);
    Append<float>(&pcd, static_cast<float>(n(1, i)));
    Append<int16_t>(&pcd, static_cast<int16_t>(-i));
    normals(2, i) = -i;
    Append<float>(&pcd, 0.01f);
  }
  ExpectExact(ReadPointFile(Write("cloud.pcd", pcd)), points, normals);
}

TEST_F(PointFileReaderTest, XyzWithCommentsCommasAndOtherExtensions) {
  const Eigen::Matrix3Xd p = SamplePoints(), n = SampleNormals();
  const std::string xyz = "# x y z nx ny nz\n\n" + AsciiRow(p, n, 0) + "\n   \n" +
                          AsciiRow(p, n, 1, ", ") + "\r\n#another comment\n" +
                          AsciiRow(p, n, 2, ",") + "\t";
  for (const std::string name : {"pts.xyz", "pts.txt", "pts.pts", "PTS.XYZ"}) {
    SCOPED_TRACE(name);
    ExpectExact(ReadPointFile(Write(name, xyz)), p, n);
  }
}

TEST_F(PointFileReaderTest, PlyWithoutNormals) {
  ExpectError(Write("mesh.ply",
                    "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                    "property float y\nproperty float z\nend_header\n1 2 3\n"),
              "no normals (vertex properties nx ny nz missing)");
}

TEST_F(PointFileReaderTest, PlyWithIncompleteNormalsOrPositions) {
  ExpectError(Write("mesh.ply",
                    "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                    "property float nx\nproperty float nz\nend_header\n1 2 3 4\n"),
              "vertex properties z missing");
  ExpectError(
      Write("mesh2.ply",
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
            "property float z\nproperty float nx\nproperty float ny\nend_header\n1 2 3 4 5\n"),
      "incomplete normals (vertex properties nz missing)");
}

TEST_F(PointFileReaderTest, PcdWithoutNormals) {
  const std::string pcd = PcdHeader("x y z", "4 4 4", "F F F", "", 1, "ascii") + "1 2 3\n";
  ExpectError(Write("cloud.pcd", pcd), "no normals (fields normal_x normal_y normal_z missing)");
}

TEST_F(PointFileReaderTest, TruncatedBinaryPly) {
  const std::string ply = BinaryPly<float>(false, "float", false, false);
  ExpectError(Write("mesh.ply", ply.substr(0, ply.size() - 1)), "truncated");
  const std::string header_only = ply.substr(0, ply.find("end_header\n") + 11);
  ExpectError(Write("header.ply", header_only), "truncated: element 'vertex' declares 3 entries");
}

TEST_F(PointFileReaderTest, EveryPrefixOfABinaryFileIsAnErrorNotACrash) {
  const std::string ply = BinaryPly<double>(true, "double", true, false);
  for (size_t size = 1; size < ply.size(); ++size) {
    ExpectError(Write("prefix.ply", ply.substr(0, size)), "");
  }
  std::string pcd =
      PcdHeader("x y z normal_x normal_y normal_z", "4 4 4 4 4 4", "F F F F F F", "", 2, "binary");
  for (int i = 0; i < 12; ++i) Append<float>(&pcd, 1.0f);
  for (size_t size = 1; size < pcd.size(); ++size) {
    ExpectError(Write("prefix.pcd", pcd.substr(0, size)), "");
  }
}

TEST_F(PointFileReaderTest, CorruptedBytesNeverCrash) {
  std::string pcd = PcdHeader("x y z _ normal_x normal_y normal_z", "4 4 4 1 4 4 8",
                              "F F F U F F F", "1 1 1 3 1 1 1", 2, "binary");
  for (int i = 0; i < 2; ++i) {
    for (int k = 0; k < 5; ++k) Append<float>(&pcd, 1.0f);
    pcd.append(3, '\0');
    Append<double>(&pcd, 1.0);
  }
  const std::pair<std::string, std::string> files[] = {
      {"corrupt.ply", BinaryPly<float>(false, "float", true, true)},
      {"corrupt_ascii.ply",
       AsciiPly("element face 1\nproperty list uchar int vertex_indices\n", "", "3 0 1 2\n")},
      {"corrupt.pcd", pcd}};
  std::mt19937 rng(12345);
  for (const auto& [name, contents] : files) {
    ASSERT_NO_THROW(ReadPointFile(Write(name, contents)));
    for (int trial = 0; trial < 300; ++trial) {
      std::string corrupted = contents;
      for (int k = 0; k < 3; ++k) {
        corrupted[rng() % corrupted.size()] = static_cast<char>(rng() % 256);
      }
      ExpectThrowsOrReads(Write(name, corrupted));
    }
  }
}

TEST_F(PointFileReaderTest, PlyHeaderWithHugeCountsDoesNotAllocate) {
  ExpectError(Write("huge.ply",
                    "ply\nformat ascii 1.0\nelement vertex 1000000000000000\nproperty float x\n"
                    "property float y\nproperty float z\nproperty float nx\nproperty float ny\n"
                    "property float nz\nend_header\n1 2 3 4 5 6\n"),
              "truncated: data ends in element 'vertex' entry 1 of 1000000000000000");
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement face 1\n"
      "property list uint int vertex_indices\nelement vertex 1\nproperty float x\n"
      "property float y\nproperty float z\nproperty float nx\nproperty float ny\n"
      "property float nz\nend_header\n";
  Append<uint32_t>(&ply, 4000000000u);
  for (int i = 0; i < 6; ++i) Append<float>(&ply, 1.0f);
  ExpectError(Write("list.ply", ply), "truncated: data ends in element 'face' entry 0 of 1");
}

TEST_F(PointFileReaderTest, PlyWithZeroVertices) {
  ExpectError(Write("empty.ply",
                    "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                    "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                    "end_header\n"),
              "vertex element has zero points");
}

TEST_F(PointFileReaderTest, AsciiPlyBadToken) {
  std::string ply = AsciiPly();
  ply.replace(ply.rfind("42.125"), 6, "4x");
  ExpectError(Write("bad.ply", ply), "line 14: '4x' is not a number");
}

TEST_F(PointFileReaderTest, PlyWithoutEndHeader) {
  std::string ply = AsciiPly();
  ply.erase(ply.find("end_header\n"), 11);
  ExpectError(Write("open.ply", ply), "no end_header line");
}

TEST_F(PointFileReaderTest, PlyWithUnknownPropertyType) {
  std::string ply = AsciiPly();
  ply.replace(ply.find("double ny"), 6, "float16");
  ExpectError(Write("types.ply", ply), "line 10: unknown property type 'float16'");
  ply = AsciiPly("element face 0\nproperty list ufloat int vertex_indices\n");
  ExpectError(Write("list.ply", ply), "line 6: unknown property type 'ufloat'");
}

TEST_F(PointFileReaderTest, PlyHeaderErrors) {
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
}

TEST_F(PointFileReaderTest, BinaryPcdShorterThanDeclared) {
  std::string pcd = PcdHeader("x y z normal_x normal_y normal_z", "4 4 4 4 4 4", "F F F F F F",
                              "1 1 1 1 1 1", 2, "binary");
  for (int i = 0; i < 11; ++i) Append<float>(&pcd, 1.0f);
  ExpectError(Write("cloud.pcd", pcd),
              "binary data has 44 bytes, expected 48 (2 points x 24 bytes)");
}

TEST_F(PointFileReaderTest, BinaryCompressedPcd) {
  const std::string pcd = PcdHeader("x y z normal_x normal_y normal_z", "4 4 4 4 4 4",
                                    "F F F F F F", "", 2, "binary_compressed") +
                          std::string(16, '\0');
  ExpectError(Write("cloud.pcd", pcd), "binary_compressed is not supported by this reader yet");
}

TEST_F(PointFileReaderTest, PcdHeaderErrors) {
  const std::string fields = "x y z normal_x normal_y normal_z";
  const std::string row = "1 2 3 0 0 1\n";
  ExpectError(Write("a.pcd", PcdHeader(fields, "4 4 4 2 4 4", "F F F F F F", "", 1, "ascii") + row),
              "field normal_x has 2 bytes, expected 4");
  ExpectError(Write("b.pcd", PcdHeader(fields, "4 4 4 4 4 4", "F F F F F Q", "", 1, "ascii") + row),
              "field normal_z has unknown TYPE 'Q'");
  ExpectError(Write("c.pcd", PcdHeader(fields, "4 4 4 4 4", "F F F F F F", "", 1, "ascii") + row),
              "SIZE has 5 entries for 6 FIELDS");
  ExpectError(
      Write("d.pcd", PcdHeader(fields, "4 4 4 4 4 4", "F F F F F F", "1 1 3 1 1 1", 1, "ascii") +
                         "1 2 3 3 3 0 0 1\n"),
      "field z has COUNT 3, expected 1");
  ExpectError(Write("e.pcd", PcdHeader(fields, "4 4 4 4 4 4", "F F F F F F", "", 1, "text") + row),
              "unknown DATA encoding 'text'");
  std::string pcd = PcdHeader(fields, "4 4 4 4 4 4", "F F F F F F", "", 2, "ascii") + row + row;
  pcd.replace(pcd.find("POINTS 2"), 8, "POINTS 3");
  ExpectError(Write("f.pcd", pcd), "POINTS 3 does not match WIDTH*HEIGHT = 2*1");
  pcd = PcdHeader(fields, "4 4 4 4 4 4", "F F F F F F", "", 2, "ascii") + row;
  pcd.erase(pcd.find("DATA"));
  ExpectError(Write("g.pcd", pcd), "no DATA line");
  pcd = PcdHeader(fields, "4 4 4 4 4 4", "F F F F F F", "", 0, "ascii");
  ExpectError(Write("h.pcd", pcd), "zero points");
}

TEST_F(PointFileReaderTest, AsciiPcdDataErrors) {
  const std::string header =
      PcdHeader("x y z normal_x normal_y normal_z", "4 4 4 4 4 4", "F F F F F F", "", 2, "ascii");
  ExpectError(Write("a.pcd", header + "1 2 3 0 0 1\n"), "truncated: only 1 of 2 points present");
  ExpectError(Write("b.pcd", header + "1 2 3 0 0 1\n1 2 3 0 0\n"),
              "line 12 has 5 values, expected 6");
  ExpectError(Write("c.pcd", header + "1 2 3 0 0 1\n1 2 3 0 z 1\n"),
              "line 12: 'z' is not a number (field normal_y)");
  ExpectError(Write("d.pcd", header + "1 2 3 0 0 1\n1 2 3 0 0 1\n1 2 3 0 0 1\n"),
              "line 13: more data than the 2 points");
  ExpectError(Write("e.pcd", PcdHeader("x y z normal_x normal_y normal_z", "4 4 4 4 4 4",
                                       "F F F F F F", "", 1000000, "ascii") +
                                 "1 2 3 0 0 1\n"),
              "truncated: only 1 of 1000000 points present");
}

TEST_F(PointFileReaderTest, XyzWrongColumnCount) {
  ExpectError(Write("pts.xyz", "# header\n1 2 3 0 0 1\n\n1 2 3 0\n"),
              "line 4 has 4 columns, expected 6");
}

TEST_F(PointFileReaderTest, XyzBadToken) {
  ExpectError(Write("pts.xyz", "1 2 3 0 0 1\n1 2 abc 0 0 1\n"), "line 2: 'abc' is not a number");
  ExpectError(Write("plus.xyz", "1 2 3 0 0 +-1\n"), "line 1: '+-1' is not a number");
}

TEST_F(PointFileReaderTest, XyzWithoutPoints) {
  ExpectError(Write("pts.xyz", "# only a comment\n\n"), "no points");
}

TEST_F(PointFileReaderTest, UnknownExtension) {
  ExpectError(Write("x.obj", "v 1 2 3\n"), "unsupported extension '.obj'");
  ExpectError(Write("noext", "1 2 3 0 0 1\n"), "no file extension");
}

TEST_F(PointFileReaderTest, MissingFileAndDirectory) {
  ExpectError(dir_ + "/missing.ply", "cannot open file");
  std::filesystem::create_directory(dir_ + "/folder.xyz");
  ExpectError(dir_ + "/folder.xyz", "is a directory");
}

TEST_F(PointFileReaderTest, EmptyFile) {
  for (const std::string name : {"empty.ply", "empty.pcd", "empty.xyz"}) {
    ExpectError(Write(name, ""), "file is empty");
  }
}

}  // namespace
}  // namespace fcgrasp::apps
