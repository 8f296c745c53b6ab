#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "fcgrasp/object_model.h"
#include "fcgrasp/synthesis.h"

namespace fcgrasp::frontend {

/// What the pictures draw of a hand placed on a grasp (`plan --hand`): its collision boxes and
/// its tip spheres, in the object's frame.
struct HandShapes {
  /// One collision box of the hand, placed in the object's frame.
  struct Box {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< the box's centre and axes
    Eigen::Vector3d size = Eigen::Vector3d::Zero();          ///< full edge lengths
  };
  /// One fingertip sphere, placed in the object's frame.
  struct Sphere {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< the sphere's centre
    double radius = 0.0;                               ///< its radius, input units
  };
  std::vector<Box> boxes;    ///< the collision boxes of the palm's and the fingers' links
  std::vector<Sphere> tips;  ///< the fingertip spheres, one per finger
};

/// How many grasps' hands the pictures draw: the first ones (more hide the object).
constexpr size_t kDrawnHands = 2;

/// Writes the object and its grasps as one ASCII PLY ("format ascii 1.0") that MeshLab and
/// CloudCompare open. Element "vertex" has x y z nx ny nz red green blue (uchar); element "edge"
/// has vertex1 vertex2 (int) red green blue (uchar). In order, the vertices are:
///   - the object's points, grey (160, 160, 160), with their outward normals;
///   - for each grasp g (colour: a palette of 8 saturated colours, cycled), for each contact c
///     (position p, outward normal n), all with normal n:
///       * the contact point p, in the grasp's colour;
///       * for each friction-cone edge force f of edges[c], the end p - L f / |f| of a segment
///         in the grasp's colour: forces push INTO the object, so the cone is drawn on the
///         finger's side, outside the object;
///       * the end p + L n of the cone axis, white (255, 255, 255).
/// The edges join each contact point to its cone-edge ends (grasp colour) and to its axis end
/// (white). L = `edge_length`; <= 0 (or NaN) means 5% of the object's bounding-box diagonal.
/// A zero or non-finite edge force gets no segment. The header's comment lines repeat this
/// layout with the vertex range, colour, basis quality and test of each grasp.
/// With `hands` (one per grasp, as `plan --hand` places them), the hands of the first
/// kDrawnHands grasps follow, in their grasps' colours: each box as its 8 corners joined by its
/// 12 edges, each tip sphere as 3 great circles of 16 segments (normals from the shape's
/// centre); a comment line gives each hand's vertex range.
/// Throws std::invalid_argument on an infinite `edge_length`, a contact index outside the
/// object, a grasp whose edges do not match its contacts or `hands` neither empty nor one per
/// grasp; std::runtime_error "<path>: cannot write ..." when the file cannot be written.
void WriteGraspPly(const std::string& path, const ObjectModel& object,
                   const std::vector<Grasp>& grasps, double edge_length = 0,
                   const std::vector<HandShapes>& hands = {});

/// Writes an SVG (1200 px wide) of three orthographic views side by side, each with a title:
/// front (x right, z up), side (y right, z up) and top (x right, y up), at one scale in all three
/// (the same object length per pixel, stated under the title). The object points are small grey
/// (\#a0a0a0) circles, at most 20,000 of them (an evenly spaced subset of the indices when there
/// are more); each grasp's contacts are circles of radius 5 in the grasp's colour (the palette of
/// WriteGraspPly) and their friction-cone edges are segments from the contact to p - L f / |f|
/// (L = 5% of the bounding-box diagonal), projected. A legend has one line per grasp, with a
/// colour square: "grasp k: basis quality q, test t" (k from 1, q with 6 significant digits,
/// t as ToString(ClosureTestKind)). Coordinates have 2 decimals and stay inside the viewBox; a
/// non-finite value is never written (the element is skipped; a non-finite quality reads "n/a").
/// A non-zero `up` (a removed table's normal, PipelineReport::up) draws the views in the table's
/// frame instead: z along `up`, x the horizontal direction nearest the input's x, y = z x x, so
/// that a standing object stands in the front and side views.
/// With `hands` (one per grasp), the hands of the first kDrawnHands grasps are drawn under the
/// contacts in their grasps' colours, each box's 12 edges and each tip sphere's outline
/// projected, and the scale takes them in.
/// Throws std::invalid_argument on a contact index outside the object, a grasp whose edges do
/// not match its contacts or `hands` neither empty nor one per grasp; std::runtime_error
/// "<path>: cannot write ..." when the file cannot be written.
void WriteGraspSvg(const std::string& path, const ObjectModel& object,
                   const std::vector<Grasp>& grasps, const std::string& title,
                   const Eigen::Vector3d& up = Eigen::Vector3d::Zero(),
                   const std::vector<HandShapes>& hands = {});

}  // namespace fcgrasp::frontend
