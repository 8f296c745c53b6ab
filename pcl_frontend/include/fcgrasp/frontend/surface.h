#pragma once

#include <Eigen/Core>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace fcgrasp::frontend {

/// What a file (or a message) holds: points, optionally normals, optionally triangles.
/// Columns are points, in the source's frame and units.
struct Surface {
  /// Positions. Values such as NaN are passed through: clouds from sensors carry them.
  Eigen::Matrix3Xd points;
  /// Normals as stored (not normalised, not validated, not oriented); 0 columns when the source
  /// has none.
  Eigen::Matrix3Xd normals;
  /// Triangles as vertex indices (polygons fan-triangulated); empty for a point cloud.
  std::vector<Eigen::Vector3i> triangles;
  /// Sensor origin when the source states one: the translation of a PCD's VIEWPOINT (set for
  /// every PCD, also when it is PCL's default). Used to orient single-view normals.
  std::optional<Eigen::Vector3d> viewpoint;
  /// True when the PCD's VIEWPOINT is PCL's default "0 0 0 1 0 0 0" (or absent): the origin may
  /// then be a real sensor position or mean nothing (DESIGN.md decides by the bounding box).
  bool viewpoint_is_default = true;
  /// Organised clouds (PCD HEIGHT > 1): width x height = points.cols(); 0 otherwise.
  int width = 0;
  /// Rows of an organised cloud (PCD HEIGHT > 1), `width` points each; 0 otherwise.
  int height = 0;
};

/// A file that cannot be read. what() is ONE line "<path>: <problem>" that names the problem
/// and the offending value, line, field or byte offset, e.g.
/// "milk.pcd: field normal_x has 2 bytes, expected 4",
/// "pts.xyz: line 7 has 4 columns, expected 3 or 6",
/// "box.stl: truncated: 12 triangles declared, 84 bytes expected after the header, 60 present".
class LoadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads points, normals and faces. The format is chosen by the extension (case-insensitive):
///   .pcd  ascii, binary, binary_compressed (fields x y z, optional normal_x normal_y normal_z;
///         F4 or F8; other fields skipped; VIEWPOINT read)
///   .ply  ascii, binary_little_endian, binary_big_endian; vertex x y z, optional nx ny nz;
///         optional face element with a vertex_indices (or vertex_index) list
///   .obj  v, vn (per-vertex normals when their count matches v and faces agree), f with
///         v, v/vt, v//vn, v/vt/vn and negative indices; other statements ignored
///   .stl  ascii and binary (a binary file is recognised by its size, even if it starts with
///         "solid"); vertices are merged when bitwise equal
///   .off  OFF and NOFF headers, comments, polygon faces
///   .xyz  (also .txt, .pts) 3 columns (x y z) or 6 (x y z nx ny nz), whitespace or commas,
///         '#' comments
/// Throws LoadError on unreadable, malformed or truncated files; never crashes and never reads
/// out of bounds, whatever the file says about its own sizes. Face indices out of range are an
/// error naming the face and the index.
Surface LoadSurface(const std::string& path);

}  // namespace fcgrasp::frontend
