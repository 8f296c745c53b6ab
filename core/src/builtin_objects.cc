#include "fcgrasp/builtin_objects.h"

#include <cmath>

#include "format.h"

namespace fcgrasp {
namespace {

struct PointsBuilder {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;
  void Add(const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
    points.push_back(p);
    normals.push_back(n);
  }
  ObjectModel Build() const {
    Eigen::Matrix3Xd p(3, points.size()), n(3, normals.size());
    for (size_t i = 0; i < points.size(); ++i) {
      p.col(i) = points[i];
      n.col(i) = normals[i];
    }
    return ObjectModel(std::move(p), std::move(n));
  }
};

}  // namespace

ObjectModel MakeSphere(double radius, int rings, int slices) {
  if (!(radius > 0.0) || rings < 1 || slices < 3) {
    internal::ThrowInvalid("sphere needs radius > 0, rings >= 1, slices >= 3; got ", radius, ", ",
                           rings, ", ", slices);
  }
  PointsBuilder b;
  b.Add(Eigen::Vector3d(0, 0, radius), Eigen::Vector3d::UnitZ());
  for (int r = 1; r <= rings; ++r) {
    const double polar = M_PI * r / (rings + 1);
    for (int s = 0; s < slices; ++s) {
      const double azimuth = 2.0 * M_PI * s / slices;
      const Eigen::Vector3d n(std::sin(polar) * std::cos(azimuth),
                              std::sin(polar) * std::sin(azimuth), std::cos(polar));
      b.Add(radius * n, n);
    }
  }
  b.Add(Eigen::Vector3d(0, 0, -radius), -Eigen::Vector3d::UnitZ());
  return b.Build();
}

ObjectModel MakeBox(const Eigen::Vector3d& size, double spacing) {
  if (!(size.minCoeff() > 0.0) || !(spacing > 0.0)) {
    internal::ThrowInvalid("box needs positive size and spacing; got size ",
                           internal::FormatVector(size), ", spacing ", spacing);
  }
  PointsBuilder b;
  const Eigen::Vector3d half = size / 2.0;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const int nu = std::max(1, static_cast<int>(std::lround(size(u) / spacing)));
    const int nv = std::max(1, static_cast<int>(std::lround(size(v) / spacing)));
    for (double sign : {1.0, -1.0}) {
      for (int i = 0; i < nu; ++i) {
        for (int j = 0; j < nv; ++j) {
          Eigen::Vector3d p;
          p(axis) = sign * half(axis);
          p(u) = -half(u) + (i + 0.5) * size(u) / nu;
          p(v) = -half(v) + (j + 0.5) * size(v) / nv;
          b.Add(p, sign * Eigen::Vector3d::Unit(axis));
        }
      }
    }
  }
  return b.Build();
}

ObjectModel MakeCylinder(double radius, double height) {
  if (!(radius > 0.0) || !(height > 0.0)) {
    internal::ThrowInvalid("cylinder needs radius > 0 and height > 0; got ", radius, ", ", height);
  }
  PointsBuilder b;
  constexpr int kSlices = 36, kRings = 24, kCapRings = 4;
  for (int r = 0; r < kRings; ++r) {
    const double z = -height / 2 + (r + 0.5) * height / kRings;
    for (int s = 0; s < kSlices; ++s) {
      const double a = 2.0 * M_PI * (s + 0.5 * (r % 2)) / kSlices;
      const Eigen::Vector3d n(std::cos(a), std::sin(a), 0.0);
      b.Add(Eigen::Vector3d(radius * n.x(), radius * n.y(), z), n);
    }
  }
  for (double sign : {1.0, -1.0}) {
    const Eigen::Vector3d n = sign * Eigen::Vector3d::UnitZ();
    b.Add(Eigen::Vector3d(0, 0, sign * height / 2), n);
    for (int ring = 1; ring <= kCapRings; ++ring) {
      const double rr = radius * ring / (kCapRings + 0.5);
      const int count = 6 * ring;
      for (int s = 0; s < count; ++s) {
        const double a = 2.0 * M_PI * s / count;
        b.Add(Eigen::Vector3d(rr * std::cos(a), rr * std::sin(a), sign * height / 2), n);
      }
    }
  }
  return b.Build();
}

std::vector<std::string> BuiltinObjectNames() { return {"sphere", "box", "cylinder"}; }

ObjectModel MakeBuiltinObject(const std::string& name) {
  if (name == "sphere") return MakeSphere();
  if (name == "box") return MakeBox();
  if (name == "cylinder") return MakeCylinder();
  internal::ThrowInvalid("unknown built-in object '", name, "' (known: sphere, box, cylinder)");
}

}  // namespace fcgrasp
