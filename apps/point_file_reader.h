#pragma once

#include <Eigen/Core>
#include <string>

namespace fcgrasp::apps {

/// Points with outward normals, as read from a file. Columns are points.
struct PointSet {
  Eigen::Matrix3Xd points;   ///< positions, in the file's frame and units
  Eigen::Matrix3Xd normals;  ///< normals as stored in the file (not normalised, not validated)
};

/// Reads a point set with normals. The format is chosen by the extension (case-insensitive):
/// .ply, .pcd, .xyz (also .txt/.pts treated as xyz). Throws std::runtime_error whose message is ONE
/// line "<path>: <problem>" naming the problem and the offending value / line / field, e.g.
/// "cloud.pcd: field normal_x has 2 bytes, expected 4", "pts.xyz: line 7 has 4 columns, expected
/// 6", "mesh.ply: no normals (vertex properties nx ny nz missing); ...", "x.obj: unsupported
/// extension '.obj'". Values such as nan and inf are passed through unchanged; validating them is
/// the caller's job.
PointSet ReadPointFile(const std::string& path);

}  // namespace fcgrasp::apps
