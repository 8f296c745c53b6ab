// Nearest neighbours of an organised cloud (a depth camera's width x height image, in its own
// optical frame) through its pixel grid: the exact k nearest, or every point within a radius,
// of a set of its points, that a k-d tree would find.
//
// A point's near neighbours in space are near it in the image, and how near follows from the
// projection: a pinhole u = fx x / z + cx, v = fy y / z + cy, fitted to the cloud's own pixels
// (Make checks that it puts every member within half a pixel of its own, and keeps the farthest
// as the slack of the bound below). For any point q
// within r of p (both in front of the camera), |u_q - u_p| <= fx r sqrt(x_p^2 + z_p^2) /
// (z_p (z_p - r)), and likewise for v. A search gathers the members in a window of pixels
// around p, takes its k nearest there, and accepts them when the window covers that bound for
// their farthest distance; otherwise it widens the window, up to kMaxHalfWindow, and then gives
// up (false: the caller asks its k-d tree).
//
// Distances are PCL's (squared, in single precision, x then y then z). The neighbours come in
// the members' order, and a k-d tree's answers are put in that order too (SortByMember), so
// the sums over a neighbourhood (its PCA, its quadric) are the same to the last bit whichever
// searched it. Sorting them by distance instead, as PCL's tree returns them, took a fifth of
// the normals' time on the mug scan's object (28,161 points, k = 100); a k-d tree's searches
// took 80 ms of CPU there, these about 9.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

namespace fcgrasp::frontend::internal {

class PixelNeighbours {
 public:
  /// The members `members` (columns of `p`, whose columns are the pixels of a `width` x `height`
  /// image, row by row) searched through the image; nullopt when `p` is not organised or no
  /// pinhole at its origin explains its pixels (a cloud moved out of its sensor's frame).
  static std::optional<PixelNeighbours> Make(const Eigen::Matrix3Xd& p, int width, int height,
                                             const std::vector<int>& members);

  /// The k nearest members of member `m` (positions in `members`, itself among them), in
  /// ascending order, with their squared distances; false when the image cannot guarantee them.
  bool Nearest(int m, int k, std::vector<int>* out, std::vector<float>* d2) const;
  /// Every member within `radius` of member `m`, in ascending order; false as Nearest.
  bool Within(int m, double radius, std::vector<int>* out, std::vector<float>* d2) const;

 private:
  PixelNeighbours() = default;
  // The half-width of the window that holds every point within `r` of member m; < 0: none does
  // (the ball reaches the camera's plane).
  double Reach(int m, double r) const;
  // Members in the window of half-width w around member m, with their squared distances.
  void Gather(int m, int w, std::vector<std::uint64_t>* found) const;
  // Gathered members into ascending order (a no-op when the members are in pixel order).
  void InMemberOrder(std::vector<int>* out, std::vector<float>* d2) const;

  int width_ = 0, height_ = 0;
  double fx_ = 0, fy_ = 0;
  double slack_ = 0;  // the farthest any member lies from its pixel, in pixels
  bool members_in_pixel_order_ = true;
  std::vector<int> member_at_;           // per pixel: its member, or -1
  std::vector<int> pixel_;               // per member: its pixel
  std::vector<Eigen::Vector3f> points_;  // per member, in single precision
};

/// Neighbours `out` and their squared distances `d2` in ascending order of `out`: the order
/// the pixel grid gives, for a k-d tree's answers.
void SortByMember(std::vector<int>* out, std::vector<float>* d2);

}  // namespace fcgrasp::frontend::internal
