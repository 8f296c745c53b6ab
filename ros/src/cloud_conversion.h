#pragma once

// sensor_msgs/PointCloud2 <-> frontend::Surface. Only message types, no roscpp node handles, no
// PCL: this translation unit compiles fast and is tested without a ROS master.

#include <sensor_msgs/PointCloud2.h>

#include <stdexcept>
#include <string>

#include "fcgrasp/frontend/surface.h"

namespace fcgrasp::ros1 {

/// A message that cannot be read. what() is ONE line naming the problem and the offending value,
/// e.g. "field normal_x has datatype INT16 (3), expected FLOAT32 (7) or FLOAT64 (8)",
/// "point_step 8 is too small for field z at offset 8 with 4 bytes",
/// "row_step 100 is less than width 30 x point_step 16 = 480",
/// "data has 100 bytes, expected height 2 x row_step 480 = 960",
/// "the cloud is empty (width 0, height 1)", "no field 'y' (fields: x z rgb)".
class CloudError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads x y z (required) and normal_x normal_y normal_z (all three or none; one or two of them
/// is an error) of every point; datatype FLOAT32 or FLOAT64, count 1 (count 0 is treated as 1
/// like PCL); other fields are skipped whatever their type, offset or count. A field we read
/// that appears twice is an error. Handles is_bigendian (byte-swap when it differs from the
/// host), row padding (row_step > width*point_step) and organised clouds (height > 1:
/// Surface::width/height set; 0 when height is 1). Points are taken row by row. Every size is
/// checked against data.size() in 64-bit arithmetic BEFORE anything is read, so a message whose
/// sizes lie never reads out of bounds; data longer than height*row_step is accepted (the tail is
/// ignored). NaN/Inf values pass through unchanged (the pipeline drops them). Surface::viewpoint
/// stays empty (the nodelet supplies the sensor origin from a parameter). Throws CloudError.
frontend::Surface SurfaceFromCloud(const sensor_msgs::PointCloud2& cloud);

/// The inverse, used by the file publisher and the tests: FLOAT32 x y z [normal_x normal_y
/// normal_z] (normals when `surface.normals` has as many columns as `surface.points`), packed
/// (point_step 12 or 24, row_step = width*point_step), little-endian on every host, height 1
/// unless surface.height > 1 (organised: then points.cols() must equal width*height).
/// is_dense is true when every value is finite. header.frame_id = frame_id, stamp left zero.
/// Throws std::invalid_argument when normals have another non-zero column count, when an
/// organised size does not match points.cols(), or when the cloud exceeds 32-bit sizes.
sensor_msgs::PointCloud2 CloudFromSurface(const frontend::Surface& surface,
                                          const std::string& frame_id);

}  // namespace fcgrasp::ros1
