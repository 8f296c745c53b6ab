#pragma once

#include <string>
#include <vector>

#include "fcgrasp/object_model.h"

namespace fcgrasp {

/// The sphere of the paper's experiments (section VI): 762 points with their normals, a UV sphere
/// of radius 0.05 m with 20 rings of 38 points between the two poles (20 * 38 + 2 = 762).
ObjectModel MakeSphere(double radius = 0.05, int rings = 20, int slices = 38);

/// A 0.10 x 0.06 x 0.04 m box centred at the origin, sampled at the centres of 5 mm cells on
/// each face (992 points) with the face normals; no point lies on an edge.
ObjectModel MakeBox(const Eigen::Vector3d& size = Eigen::Vector3d(0.10, 0.06, 0.04),
                    double spacing = 0.005);

/// A closed cylinder of radius 0.03 m and height 0.12 m along z, centred at the origin: 36 x 24
/// points on the side and concentric rings on both caps, with outward normals.
ObjectModel MakeCylinder(double radius = 0.03, double height = 0.12);

/// Names accepted by MakeBuiltinObject: "sphere", "box", "cylinder".
std::vector<std::string> BuiltinObjectNames();

/// The built-in object of that name; throws std::invalid_argument naming an unknown one.
ObjectModel MakeBuiltinObject(const std::string& name);

}  // namespace fcgrasp
