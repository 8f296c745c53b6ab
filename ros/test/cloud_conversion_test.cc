#include "cloud_conversion.h"
#include "view_merging.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

namespace fcgrasp::ros1 {
namespace {

using frontend::Surface;
using sensor_msgs::PointCloud2;
using sensor_msgs::PointField;

constexpr uint8_t kF32 = PointField::FLOAT32;
constexpr uint8_t kF64 = PointField::FLOAT64;

PointField Field(const std::string& name, uint32_t offset, uint8_t datatype = kF32,
                 uint32_t count = 1) {
  PointField field;
  field.name = name;
  field.offset = offset;
  field.datatype = datatype;
  field.count = count;
  return field;
}

// A little-endian message whose bytes (padding included) are all 0xcd until Put writes them.
PointCloud2 Layout(uint32_t width, uint32_t height, uint32_t point_step, uint32_t row_step,
                   std::vector<PointField> fields) {
  PointCloud2 cloud;
  cloud.width = width;
  cloud.height = height;
  cloud.point_step = point_step;
  cloud.row_step = row_step;
  cloud.fields = std::move(fields);
  cloud.is_bigendian = false;
  cloud.data.assign(static_cast<size_t>(uint64_t{height} * row_step), 0xcd);
  return cloud;
}

PointCloud2 XyzLayout(uint32_t width, uint32_t height = 1) {
  return Layout(width, height, 12, 12 * width, {Field("x", 0), Field("y", 4), Field("z", 8)});
}

// Writes `value` little-endian from its bits, independently of the host and of the code tested.
template <typename T>
void Put(PointCloud2* cloud, uint32_t row, uint32_t col, uint32_t offset, T value) {
  static_assert(sizeof(T) == 4 || sizeof(T) == 8, "float or double");
  using Bits = std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>;
  Bits bits = 0;
  std::memcpy(&bits, &value, sizeof(T));
  const size_t start = size_t{row} * cloud->row_step + size_t{col} * cloud->point_step + offset;
  for (size_t i = 0; i < sizeof(T); ++i) cloud->data.at(start + i) = uint8_t(bits >> (8 * i));
}

// Bitwise-exact comparison (so -0.0 and 0.0 differ, and NaN equals NaN).
::testing::AssertionResult SameBits(const Eigen::Matrix3Xd& actual,
                                    const Eigen::Matrix3Xd& expected) {
  if (actual.cols() != expected.cols()) {
    return ::testing::AssertionFailure()
           << actual.cols() << " columns, expected " << expected.cols();
  }
  for (Eigen::Index i = 0; i < actual.cols(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (std::memcmp(&actual(k, i), &expected(k, i), sizeof(double)) != 0) {
        return ::testing::AssertionFailure() << "(" << k << ", " << i << ") is " << actual(k, i)
                                             << ", expected " << expected(k, i);
      }
    }
  }
  return ::testing::AssertionSuccess();
}

// SurfaceFromCloud throws a CloudError whose what() is exactly `expected`.
::testing::AssertionResult RejectedWith(const PointCloud2& cloud, const std::string& expected) {
  try {
    SurfaceFromCloud(cloud);
  } catch (const CloudError& error) {
    if (error.what() == expected) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "what() is \"" << error.what() << "\", expected \"" << expected << "\"";
  } catch (const std::exception& error) {
    return ::testing::AssertionFailure() << "threw another exception: " << error.what();
  }
  return ::testing::AssertionFailure() << "accepted, expected \"" << expected << "\"";
}

// Values exact in float (the message type), chosen so that a byte-order or offset mistake shows.
Eigen::Matrix3Xd SamplePoints() {
  Eigen::Matrix3Xd points(3, 4);
  points << 0.1, -2.5e-3, 1e10, -0.0,   //
      1.0 / 3.0, 7.0, -123.456, 1e-30,  //
      42.125, 6.02214076e23, -1.0, 3.0;
  return points.cast<float>().cast<double>();
}

Eigen::Matrix3Xd SampleNormals() {
  Eigen::Matrix3Xd normals(3, 4);
  normals << 1, 0, 0.6, -0.1,  //
      0, -1, 0.8, 0.7,         //
      0.2, 0.3, -0.9, 0.5;
  return normals.cast<float>().cast<double>();
}

TEST(CloudFromSurface, WritesPackedLittleEndianFloat32) {
  Surface surface;
  surface.points = SamplePoints();
  surface.points(0, 0) = 1.0;  // 0x3f800000
  const PointCloud2 cloud = CloudFromSurface(surface, "camera");
  EXPECT_EQ(cloud.header.frame_id, "camera");
  EXPECT_EQ(cloud.width, 4u);
  EXPECT_EQ(cloud.height, 1u);
  EXPECT_EQ(cloud.point_step, 12u);
  EXPECT_EQ(cloud.row_step, 48u);
  EXPECT_FALSE(cloud.is_bigendian);
  EXPECT_TRUE(cloud.is_dense);
  ASSERT_EQ(cloud.fields.size(), 3u);
  const char* names[] = {"x", "y", "z"};
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(cloud.fields[k].name, names[k]);
    EXPECT_EQ(cloud.fields[k].offset, 4 * k);
    EXPECT_EQ(cloud.fields[k].datatype, kF32);
    EXPECT_EQ(cloud.fields[k].count, 1u);
  }
  ASSERT_EQ(cloud.data.size(), 48u);
  EXPECT_EQ(cloud.data[0], 0x00);
  EXPECT_EQ(cloud.data[1], 0x00);
  EXPECT_EQ(cloud.data[2], 0x80);
  EXPECT_EQ(cloud.data[3], 0x3f);
}

TEST(CloudConversion, RoundTripWithoutNormals) {
  Surface surface;
  surface.points = SamplePoints();
  const Surface back = SurfaceFromCloud(CloudFromSurface(surface, "base"));
  EXPECT_TRUE(SameBits(back.points, surface.points));
  EXPECT_EQ(back.normals.cols(), 0);
  EXPECT_EQ(back.width, 0);
  EXPECT_EQ(back.height, 0);
  EXPECT_FALSE(back.viewpoint.has_value());
  EXPECT_TRUE(back.triangles.empty());
}

TEST(CloudConversion, RoundTripWithNormals) {
  Surface surface;
  surface.points = SamplePoints();
  surface.normals = SampleNormals();
  const PointCloud2 cloud = CloudFromSurface(surface, "base");
  EXPECT_EQ(cloud.point_step, 24u);
  ASSERT_EQ(cloud.fields.size(), 6u);
  EXPECT_EQ(cloud.fields[3].name, "normal_x");
  EXPECT_EQ(cloud.fields[5].name, "normal_z");
  EXPECT_EQ(cloud.fields[5].offset, 20u);
  const Surface back = SurfaceFromCloud(cloud);
  EXPECT_TRUE(SameBits(back.points, surface.points));
  EXPECT_TRUE(SameBits(back.normals, surface.normals));
}

TEST(CloudConversion, NanAndInfPassThrough) {
  Surface surface;
  surface.points = SamplePoints();
  surface.points(1, 2) = std::numeric_limits<double>::quiet_NaN();
  surface.points(2, 3) = -std::numeric_limits<double>::infinity();
  const PointCloud2 cloud = CloudFromSurface(surface, "base");
  EXPECT_FALSE(cloud.is_dense);
  const Surface back = SurfaceFromCloud(cloud);
  ASSERT_EQ(back.points.cols(), 4);
  EXPECT_TRUE(std::isnan(back.points(1, 2)));
  EXPECT_EQ(back.points(2, 3), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(back.points(0, 2), surface.points(0, 2));
}

TEST(CloudConversion, Organised2x3RoundTrip) {
  Surface surface;
  surface.points.resize(3, 6);
  for (int i = 0; i < 6; ++i) surface.points.col(i) << i, 10 + i, 20 + i;
  surface.width = 3;
  surface.height = 2;
  const PointCloud2 cloud = CloudFromSurface(surface, "base");
  EXPECT_EQ(cloud.width, 3u);
  EXPECT_EQ(cloud.height, 2u);
  EXPECT_EQ(cloud.row_step, 36u);
  const Surface back = SurfaceFromCloud(cloud);
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.height, 2);
  EXPECT_TRUE(SameBits(back.points, surface.points));
}

TEST(SurfaceFromCloud, OrganisedCloudIsReadRowByRow) {
  PointCloud2 cloud = XyzLayout(3, 2);
  for (uint32_t r = 0; r < 2; ++r) {
    for (uint32_t c = 0; c < 3; ++c) {
      Put(&cloud, r, c, 0, float(c));
      Put(&cloud, r, c, 4, float(r));
      Put(&cloud, r, c, 8, float(10 * r + c));
    }
  }
  const Surface surface = SurfaceFromCloud(cloud);
  EXPECT_EQ(surface.width, 3);
  EXPECT_EQ(surface.height, 2);
  ASSERT_EQ(surface.points.cols(), 6);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(surface.points.col(i), Eigen::Vector3d(i % 3, i / 3, 10 * (i / 3) + i % 3)) << i;
  }
}

TEST(SurfaceFromCloud, RowPaddingIsSkipped) {
  // 16-byte points (4 of padding) and 60-byte rows (12 of padding), all padding 0xcd.
  PointCloud2 cloud = Layout(3, 2, 16, 60, {Field("x", 0), Field("y", 4), Field("z", 8)});
  for (uint32_t r = 0; r < 2; ++r) {
    for (uint32_t c = 0; c < 3; ++c) {
      Put(&cloud, r, c, 0, 1.5f + float(c));
      Put(&cloud, r, c, 4, -0.25f * float(r + 1));
      Put(&cloud, r, c, 8, float(100 * r + c));
    }
  }
  const Surface surface = SurfaceFromCloud(cloud);
  ASSERT_EQ(surface.points.cols(), 6);
  for (int i = 0; i < 6; ++i) {
    const int r = i / 3;
    const int c = i % 3;
    EXPECT_EQ(surface.points.col(i), Eigen::Vector3d(1.5 + c, -0.25 * (r + 1), 100 * r + c)) << i;
  }
}

TEST(SurfaceFromCloud, DataLongerThanDeclaredIsAccepted) {
  PointCloud2 cloud = XyzLayout(1);
  Put(&cloud, 0, 0, 0, 1.0f);
  Put(&cloud, 0, 0, 4, 2.0f);
  Put(&cloud, 0, 0, 8, 3.0f);
  cloud.data.resize(20, 0xff);
  const Surface surface = SurfaceFromCloud(cloud);
  ASSERT_EQ(surface.points.cols(), 1);
  EXPECT_EQ(surface.points.col(0), Eigen::Vector3d(1, 2, 3));
}

TEST(SurfaceFromCloud, BigEndianMessage) {
  // Bytes written by hand: x y z FLOAT32 big-endian, then normal_x normal_y normal_z FLOAT64.
  PointCloud2 cloud;
  cloud.width = 2;
  cloud.height = 1;
  cloud.point_step = 36;
  cloud.row_step = 72;
  cloud.is_bigendian = true;
  cloud.fields = {Field("x", 0),
                  Field("y", 4),
                  Field("z", 8),
                  Field("normal_x", 12, kF64),
                  Field("normal_y", 20, kF64),
                  Field("normal_z", 28, kF64)};
  cloud.data = {
      0x3f, 0x80, 0x00, 0x00,                          // x 1.0f
      0xc0, 0x00, 0x00, 0x00,                          // y -2.0f
      0x3e, 0x20, 0x00, 0x00,                          // z 0.15625f
      0x3f, 0xf0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // normal_x 1.0
      0x3f, 0xb9, 0x99, 0x99, 0x99, 0x99, 0x99, 0x9a,  // normal_y 0.1
      0xc0, 0x09, 0x21, 0xfb, 0x54, 0x44, 0x2d, 0x18,  // normal_z -pi
      0x42, 0xf6, 0xe9, 0x79,                          // x 123.456f
      0x00, 0x00, 0x00, 0x01,                          // y smallest subnormal float
      0x7f, 0x80, 0x00, 0x00,                          // z +inf
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // normal_x 0.0
      0x80, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // normal_y -0.0
      0x40, 0x45, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // normal_z 42.0
  };
  const Surface surface = SurfaceFromCloud(cloud);
  Eigen::Matrix3Xd points(3, 2);
  points << 1.0, double(123.456f),                             //
      -2.0, double(std::numeric_limits<float>::denorm_min()),  //
      0.15625, std::numeric_limits<double>::infinity();
  Eigen::Matrix3Xd normals(3, 2);
  normals << 1.0, 0.0,  //
      0.1, -0.0,        //
      -M_PI, 42.0;
  EXPECT_TRUE(SameBits(surface.points, points));
  EXPECT_TRUE(SameBits(surface.normals, normals));

  // The same bytes flagged little-endian read as other values.
  cloud.is_bigendian = false;
  EXPECT_NE(SurfaceFromCloud(cloud).points(0, 0), 1.0);
}

TEST(SurfaceFromCloud, Float64AndMixedFields) {
  // x and normal_y FLOAT64, the others FLOAT32; values that float cannot hold.
  PointCloud2 cloud =
      Layout(2, 1, 32, 64,
             {Field("x", 0, kF64), Field("y", 8), Field("z", 12), Field("normal_x", 16),
              Field("normal_y", 20, kF64), Field("normal_z", 28)});
  for (uint32_t c = 0; c < 2; ++c) {
    Put(&cloud, 0, c, 0, 0.1 + c);
    Put(&cloud, 0, c, 8, 2.5f);
    Put(&cloud, 0, c, 12, -3.0f);
    Put(&cloud, 0, c, 16, 0.0f);
    Put(&cloud, 0, c, 20, 1.0 / 3.0);
    Put(&cloud, 0, c, 28, 0.75f);
  }
  const Surface surface = SurfaceFromCloud(cloud);
  ASSERT_EQ(surface.points.cols(), 2);
  ASSERT_EQ(surface.normals.cols(), 2);
  EXPECT_EQ(surface.points(0, 0), 0.1);
  EXPECT_EQ(surface.points(0, 1), 1.1);
  EXPECT_EQ(surface.points.col(1).tail<2>(), Eigen::Vector2d(2.5, -3.0));
  EXPECT_EQ(surface.normals.col(1), Eigen::Vector3d(0.0, 1.0 / 3.0, 0.75));
}

TEST(SurfaceFromCloud, OtherFieldsAreSkippedWhateverTheyAre) {
  // rgb at offset 1, x y z at odd (unaligned) offsets, intensity between them, a count-3 label,
  // a field of unknown datatype, and one that even extends past point_step: none is read.
  PointCloud2 cloud =
      Layout(2, 1, 27, 54,
             {Field("rgb", 1, PointField::UINT32), Field("x", 5), Field("intensity", 9),
              Field("y", 13), Field("z", 17), Field("label", 21, PointField::UINT8, 3),
              Field("odd", 24, 42, 9), Field("beyond", 25, kF64)});
  for (uint32_t c = 0; c < 2; ++c) {
    Put(&cloud, 0, c, 1, 0xffffffffu);
    Put(&cloud, 0, c, 5, 0.5f + c);
    Put(&cloud, 0, c, 9, std::numeric_limits<float>::quiet_NaN());
    Put(&cloud, 0, c, 13, -7.25f);
    Put(&cloud, 0, c, 17, 1e-3f);
  }
  const Surface surface = SurfaceFromCloud(cloud);
  ASSERT_EQ(surface.points.cols(), 2);
  EXPECT_EQ(surface.normals.cols(), 0);
  for (int c = 0; c < 2; ++c) {
    EXPECT_EQ(surface.points.col(c), Eigen::Vector3d(0.5 + c, -7.25, double(1e-3f))) << c;
  }
}

TEST(SurfaceFromCloud, CountZeroIsReadAsOne) {
  PointCloud2 cloud = Layout(1, 1, 12, 12, {Field("x", 0, kF32, 0), Field("y", 4), Field("z", 8)});
  Put(&cloud, 0, 0, 0, 4.0f);
  Put(&cloud, 0, 0, 4, 5.0f);
  Put(&cloud, 0, 0, 8, 6.0f);
  const Surface surface = SurfaceFromCloud(cloud);
  ASSERT_EQ(surface.points.cols(), 1);
  EXPECT_EQ(surface.points.col(0), Eigen::Vector3d(4, 5, 6));
}

TEST(SurfaceFromCloud, RejectsEmptyCloud) {
  EXPECT_TRUE(RejectedWith(XyzLayout(0, 1), "the cloud is empty (width 0, height 1)"));
  EXPECT_TRUE(RejectedWith(XyzLayout(5, 0), "the cloud is empty (width 5, height 0)"));
}

TEST(SurfaceFromCloud, RejectsMissingCoordinate) {
  EXPECT_TRUE(RejectedWith(Layout(1, 1, 12, 12, {Field("x", 0), Field("z", 4), Field("rgb", 8)}),
                           "no field 'y' (fields: x z rgb)"));
  EXPECT_TRUE(RejectedWith(Layout(1, 1, 12, 12, {Field("y", 4), Field("z", 8)}),
                           "no field 'x' (fields: y z)"));
  EXPECT_TRUE(RejectedWith(Layout(1, 1, 12, 12, {Field("x", 0), Field("y", 4), Field("Z", 8)}),
                           "no field 'z' (fields: x y Z)"));
  EXPECT_TRUE(RejectedWith(Layout(1, 1, 12, 12, {}), "no field 'x' (fields: none)"));
  // A name that would break the one-line message is escaped.
  EXPECT_TRUE(RejectedWith(Layout(1, 1, 12, 12, {Field("x", 0), Field("y\n", 4), Field("z", 8)}),
                           "no field 'y' (fields: x y\\x0a z)"));
}

// Found by fuzz_cloud (fuzz/regressions/fuzz_cloud/): 16 names of unprintable bytes, each
// escaped to four characters, made a 4 KB message.
TEST(SurfaceFromCloud, MessageStaysShortWhateverTheFieldNames) {
  std::vector<PointField> fields = {Field("x", 0)};
  for (int i = 0; i < 15; ++i) fields.push_back(Field(std::string(31, '\xff'), 4));
  try {
    SurfaceFromCloud(Layout(1, 1, 12, 12, fields));
    FAIL() << "accepted a cloud without y";
  } catch (const CloudError& e) {
    const std::string what = e.what();
    EXPECT_LT(what.size(), 300u) << what;
    EXPECT_EQ(what.rfind("no field 'y' (fields: x \\xff\\xff", 0), 0u) << what;
    EXPECT_NE(what.find("(16 in all)"), std::string::npos) << what;
  }
}

TEST(SurfaceFromCloud, RejectsDuplicateField) {
  EXPECT_TRUE(RejectedWith(
      Layout(1, 1, 16, 16, {Field("x", 0), Field("y", 4), Field("z", 8), Field("x", 12)}),
      "field x appears twice (offsets 0 and 12)"));
}

TEST(SurfaceFromCloud, RejectsWrongDatatype) {
  PointCloud2 cloud = Layout(1, 1, 24, 24,
                             {Field("x", 0), Field("y", 4), Field("z", 8), Field("normal_x", 12, 3),
                              Field("normal_y", 16), Field("normal_z", 20)});
  EXPECT_TRUE(RejectedWith(cloud,
                           "field normal_x has datatype INT16 (3), expected FLOAT32 (7) or "
                           "FLOAT64 (8)"));
  cloud.fields[3].datatype = kF32;
  cloud.fields[1].datatype = 0;
  EXPECT_TRUE(
      RejectedWith(cloud, "field y has datatype unknown (0), expected FLOAT32 (7) or FLOAT64 (8)"));
  cloud.fields[1].datatype = 200;
  EXPECT_TRUE(RejectedWith(
      cloud, "field y has datatype unknown (200), expected FLOAT32 (7) or FLOAT64 (8)"));
}

TEST(SurfaceFromCloud, RejectsCountTwo) {
  PointCloud2 cloud = XyzLayout(2);
  cloud.fields[2].count = 2;
  EXPECT_TRUE(RejectedWith(cloud, "field z has count 2, expected 1"));
}

TEST(SurfaceFromCloud, RejectsFieldPastPointStep) {
  EXPECT_TRUE(RejectedWith(Layout(2, 1, 8, 16, {Field("x", 0), Field("y", 4), Field("z", 8)}),
                           "point_step 8 is too small for field z at offset 8 with 4 bytes"));
  EXPECT_TRUE(
      RejectedWith(Layout(2, 1, 12, 24, {Field("x", 0), Field("y", 4), Field("z", 8, kF64)}),
                   "point_step 12 is too small for field z at offset 8 with 8 bytes"));
  // offset + size would wrap in 32 bits.
  EXPECT_TRUE(
      RejectedWith(Layout(1, 1, 12, 12, {Field("x", 0xfffffffe), Field("y", 4), Field("z", 8)}),
                   "point_step 12 is too small for field x at offset 4294967294 with 4 bytes"));
}

TEST(SurfaceFromCloud, RejectsPointStepZero) {
  EXPECT_TRUE(RejectedWith(Layout(4, 1, 0, 0, {Field("x", 0), Field("y", 4), Field("z", 8)}),
                           "point_step 0 is too small for field x at offset 0 with 4 bytes"));
}

TEST(SurfaceFromCloud, RejectsShortRowStep) {
  PointCloud2 cloud = Layout(30, 1, 16, 100, {Field("x", 0), Field("y", 4), Field("z", 8)});
  cloud.data.resize(480);
  EXPECT_TRUE(RejectedWith(cloud, "row_step 100 is less than width 30 x point_step 16 = 480"));
}

TEST(SurfaceFromCloud, RejectsShortData) {
  PointCloud2 cloud = Layout(30, 2, 16, 480, {Field("x", 0), Field("y", 4), Field("z", 8)});
  cloud.data.resize(100);
  EXPECT_TRUE(RejectedWith(cloud, "data has 100 bytes, expected height 2 x row_step 480 = 960"));
  // One byte short is still short.
  cloud.data.resize(959);
  EXPECT_TRUE(RejectedWith(cloud, "data has 959 bytes, expected height 2 x row_step 480 = 960"));
}

// Sizes whose products wrap in 32 bits, so that a 32-bit check would let them through.
TEST(SurfaceFromCloud, RejectsSizesThatOverflow32Bits) {
  // width x point_step = 2^32, 0 in 32 bits.
  PointCloud2 cloud = Layout(1u << 28, 1, 16, 0, {Field("x", 0), Field("y", 4), Field("z", 8)});
  cloud.data.resize(16);
  EXPECT_TRUE(
      RejectedWith(cloud, "row_step 0 is less than width 268435456 x point_step 16 = 4294967296"));
  // height x row_step = 2^32.
  cloud = Layout(1, 1, 16, 16, {Field("x", 0), Field("y", 4), Field("z", 8)});
  cloud.height = 16;
  cloud.row_step = 1u << 28;
  EXPECT_TRUE(RejectedWith(
      cloud, "data has 16 bytes, expected height 16 x row_step 268435456 = 4294967296"));
  // width x height = 2^32 points (0 in 32 bits) and height x row_step = 2^36 (0 in 32 bits).
  cloud = Layout(1, 1, 16, 16, {Field("x", 0), Field("y", 4), Field("z", 8)});
  cloud.width = 1u << 20;
  cloud.height = 1u << 12;
  cloud.row_step = 1u << 24;
  EXPECT_TRUE(RejectedWith(
      cloud, "data has 16 bytes, expected height 4096 x row_step 16777216 = 68719476736"));
  // The largest sizes a message can state.
  cloud.width = cloud.height = cloud.point_step = cloud.row_step = 0xffffffffu;
  EXPECT_TRUE(RejectedWith(cloud,
                           "row_step 4294967295 is less than width 4294967295 x point_step "
                           "4294967295 = 18446744065119617025"));
}

TEST(SurfaceFromCloud, RejectsIncompleteNormals) {
  PointCloud2 cloud =
      Layout(1, 1, 16, 16, {Field("x", 0), Field("y", 4), Field("z", 8), Field("normal_x", 12)});
  EXPECT_TRUE(RejectedWith(
      cloud,
      "normals need all of normal_x normal_y normal_z or none, the cloud has only normal_x"));
  cloud = Layout(
      1, 1, 20, 20,
      {Field("normal_z", 16), Field("x", 0), Field("y", 4), Field("z", 8), Field("normal_x", 12)});
  EXPECT_TRUE(RejectedWith(cloud,
                           "normals need all of normal_x normal_y normal_z or none, the cloud has "
                           "only normal_x normal_z"));
}

TEST(CloudFromSurface, RejectsInconsistentSurface) {
  Surface surface;
  surface.points = SamplePoints();
  surface.normals = SampleNormals().leftCols(3);
  EXPECT_THROW(CloudFromSurface(surface, "base"), std::invalid_argument);
  surface.normals.resize(3, 0);
  surface.width = 3;
  surface.height = 2;
  EXPECT_THROW(CloudFromSurface(surface, "base"), std::invalid_argument);
  surface.width = 2;
  EXPECT_NO_THROW(CloudFromSurface(surface, "base"));
}

// Mutations of valid messages: whatever the sizes say, the result is a Surface of width x height
// points or a one-line CloudError. Run under -fsanitize=address,undefined, this also shows that
// no read leaves the buffer (data is reallocated to its exact size so ASan sees its end).
TEST(SurfaceFromCloud, RandomMutationsNeverCrash) {
  std::mt19937 gen(20240613);
  const auto uniform = [&gen](uint64_t lo, uint64_t hi) {
    return std::uniform_int_distribution<uint64_t>(lo, hi)(gen);
  };
  const auto size_value = [&](uint64_t current) -> uint32_t {
    switch (uniform(0, 7)) {
      case 0:
        return 0;
      case 1:
        return uint32_t(current + 1);
      case 2:
        return uint32_t(current - 1);
      case 3:
        return uint32_t(uniform(0, 64));
      case 4:
        return uint32_t(1) << uniform(0, 31);
      case 5:
        return 0xffffffffu - uint32_t(uniform(0, 16));
      case 6:
        return uint32_t(current * uniform(2, 4));
      default:
        return uint32_t(uniform(0, 0xffffffffu));
    }
  };
  int accepted = 0;
  int rejected = 0;
  for (int iteration = 0; iteration < 20000; ++iteration) {
    // A valid message: random size, normals or not, FLOAT64 or not, padding, byte order.
    const bool normals = uniform(0, 1) == 1;
    const bool doubles = uniform(0, 2) == 0;
    const uint32_t value_bytes = doubles ? 8 : 4;
    const uint32_t width = uint32_t(uniform(1, 6));
    const uint32_t height = uint32_t(uniform(1, 3));
    const uint32_t point_step = (normals ? 6 : 3) * value_bytes + uint32_t(uniform(0, 5));
    const uint32_t row_step = width * point_step + uint32_t(uniform(0, 7));
    std::vector<PointField> fields = {Field("x", 0, doubles ? kF64 : kF32),
                                      Field("y", value_bytes, doubles ? kF64 : kF32),
                                      Field("z", 2 * value_bytes, doubles ? kF64 : kF32)};
    if (normals) {
      fields.push_back(Field("normal_x", 3 * value_bytes, doubles ? kF64 : kF32));
      fields.push_back(Field("normal_y", 4 * value_bytes, doubles ? kF64 : kF32));
      fields.push_back(Field("normal_z", 5 * value_bytes, doubles ? kF64 : kF32));
    }
    if (uniform(0, 1) == 1) fields.push_back(Field("rgb", uint32_t(uniform(0, 40)), 6));
    PointCloud2 cloud = Layout(width, height, point_step, row_step, fields);
    for (uint8_t& byte : cloud.data) byte = uint8_t(uniform(0, 255));
    cloud.is_bigendian = uniform(0, 1) == 1;

    const int mutations = int(uniform(0, 3));
    for (int m = 0; m < mutations; ++m) {
      PointField& field = cloud.fields[size_t(uniform(0, cloud.fields.size() - 1))];
      switch (uniform(0, 9)) {
        case 0:
          cloud.width = size_value(cloud.width);
          break;
        case 1:
          cloud.height = size_value(cloud.height);
          break;
        case 2:
          cloud.point_step = size_value(cloud.point_step);
          break;
        case 3:
          cloud.row_step = size_value(cloud.row_step);
          break;
        case 4:
          field.offset = size_value(field.offset);
          break;
        case 5:
          field.datatype = uint8_t(uniform(0, 10));
          break;
        case 6:
          field.count = uint32_t(uniform(0, 3));
          break;
        case 7:
          cloud.data.resize(size_t(uniform(0, cloud.data.size() + 8)));
          break;
        case 8:
          cloud.fields.erase(cloud.fields.begin() + long(uniform(0, cloud.fields.size() - 1)));
          break;
        default:
          cloud.fields.push_back(cloud.fields[size_t(uniform(0, cloud.fields.size() - 1))]);
      }
      if (cloud.fields.empty()) break;
    }
    cloud.data = std::vector<uint8_t>(cloud.data.begin(), cloud.data.end());

    try {
      const Surface surface = SurfaceFromCloud(cloud);
      const uint64_t count = uint64_t{cloud.width} * cloud.height;
      ASSERT_EQ(uint64_t(surface.points.cols()), count) << "iteration " << iteration;
      ASSERT_TRUE(surface.normals.cols() == 0 || uint64_t(surface.normals.cols()) == count)
          << "iteration " << iteration;
      ASSERT_EQ(surface.height, cloud.height > 1 ? int(cloud.height) : 0);
      ASSERT_EQ(surface.width, cloud.height > 1 ? int(cloud.width) : 0);
      ++accepted;
    } catch (const CloudError& error) {
      const std::string what = error.what();
      ASSERT_FALSE(what.empty()) << "iteration " << iteration;
      ASSERT_EQ(what.find('\n'), std::string::npos) << "iteration " << iteration << ": " << what;
      ASSERT_LT(what.size(), 400u) << "iteration " << iteration << ": " << what;
      ++rejected;
    } catch (const std::exception& error) {
      FAIL() << "iteration " << iteration << " threw another exception: " << error.what();
    }
  }
  // Both outcomes are exercised, so the loop tests something either way.
  EXPECT_GT(accepted, 2000);
  EXPECT_GT(rejected, 2000);
  std::printf("random mutations: %d accepted, %d rejected\n", accepted, rejected);
}

// A cloud moved into the fixed frame: its points and normals turned and moved by the transform,
// its viewpoint the origin of its own frame there (ROS's camera-frame convention).
TEST(ViewMerging, SurfaceInFrameMovesPointsAndTurnsNormals) {
  frontend::Surface s;
  s.points.resize(3, 2);
  s.points << 1, 0, 0, 2, 0, 3;
  s.normals.resize(3, 2);
  s.normals << 1, 0, 0, 0, 0, 1;
  const sensor_msgs::PointCloud2 cloud = CloudFromSurface(s, "camera");
  geometry_msgs::TransformStamped t;  // camera in world: 90 degrees about z, then (10, 20, 30)
  t.transform.translation.x = 10;
  t.transform.translation.y = 20;
  t.transform.translation.z = 30;
  t.transform.rotation.z = std::sqrt(0.5);
  t.transform.rotation.w = std::sqrt(0.5);
  const frontend::Surface w = SurfaceInFrame(cloud, t);
  ASSERT_EQ(w.points.cols(), 2);
  // (1, 0, 0) -> (0, 1, 0) + t; (0, 2, 3) -> (-2, 0, 3) + t.
  EXPECT_NEAR((w.points.col(0) - Eigen::Vector3d(10, 21, 30)).norm(), 0, 1e-6);
  EXPECT_NEAR((w.points.col(1) - Eigen::Vector3d(8, 20, 33)).norm(), 0, 1e-6);
  ASSERT_EQ(w.normals.cols(), 2);
  EXPECT_NEAR((w.normals.col(0) - Eigen::Vector3d(0, 1, 0)).norm(), 0, 1e-6);
  EXPECT_NEAR((w.normals.col(1) - Eigen::Vector3d(0, 0, 1)).norm(), 0, 1e-6);
  ASSERT_TRUE(w.viewpoint.has_value());
  EXPECT_EQ(*w.viewpoint, Eigen::Vector3d(10, 20, 30));
  EXPECT_FALSE(w.viewpoint_is_default);
}

TEST(ViewMerging, HistoryKeepsTheLastViews) {
  ViewHistory history(2);
  frontend::Surface a, b, c;
  a.points = Eigen::Matrix3Xd::Zero(3, 1);
  b.points = Eigen::Matrix3Xd::Zero(3, 2);
  c.points = Eigen::Matrix3Xd::Zero(3, 3);
  EXPECT_EQ(history.Add(a).size(), 1u);
  EXPECT_EQ(history.Add(b).size(), 2u);
  const std::vector<frontend::Surface> last = history.Add(c);
  ASSERT_EQ(last.size(), 2u);
  EXPECT_EQ(last[0].points.cols(), 2);  // oldest first
  EXPECT_EQ(last[1].points.cols(), 3);
}

}  // namespace
}  // namespace fcgrasp::ros1
