#pragma once

// numpy arrays in and out of the module: shape, dtype and layout checked with one-line messages
// that name the argument and the offending value (ValueError), copied only when the layout is
// not the one the library stores.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "fcgrasp/object_model.h"
#include "fcgrasp/wrench.h"

namespace fcgrasp::python {

namespace py = pybind11;

/// Contact index rows, one grasp per row (K x n, row-major).
using ContactRows = Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// An N x 3 float64 array (C or Fortran order; a list is converted) as the library's 3 x N
/// columns. `name` is the argument's name in messages: "points: expected an N x 3 array, got
/// shape (5, 2)". Non-finite values are left to the library, which names the point.
Eigen::Matrix3Xd PointColumns(const py::handle& value, const char* name);

/// The object model of N x 3 points and normals, with the torque reference (a 3-vector or None:
/// the centroid) and scale (a float or None: the largest distance from it). Built with the GIL
/// released; the library's own checks name any NaN or zero normal.
/// `normal_error_deg` and `orientation_confidence` (N numbers each, or None) are the normals'
/// uncertainty (NormalUncertainty, the error in degrees here), as load()'s report gives them;
/// `observed` (N booleans, or None: all seen) which points a sensor saw (ObjectModelOptions).
ObjectModel ModelFromArrays(const py::handle& points, const py::handle& normals,
                            const py::handle& torque_reference, const py::handle& torque_scale,
                            const py::handle& normal_error_deg = py::none(),
                            const py::handle& orientation_confidence = py::none(),
                            const py::handle& observed = py::none());

/// A 3-vector (any sequence of 3 float64), or nullopt for None.
std::optional<Eigen::Vector3d> OptionalVector3(const py::handle& value, const char* name);

/// A K x n integer array (C or Fortran order; a list is converted) of point indices in
/// [0, points). A 1-D array of n indices is one row.
ContactRows ContactIndexRows(const py::handle& value, const char* name, int points);

/// A 1-D integer array of point indices in [0, points), or an empty vector for None.
std::vector<int> IndexList(const py::handle& value, const char* name, int points);

/// Wrench matrices: a 6 x k float64 array (one set) or B x 6 x k (a batch of B sets).
struct WrenchSets {
  std::vector<WrenchMatrix> sets;
  bool batch = false;  ///< the input was B x 6 x k
};
WrenchSets WrenchArrays(const py::handle& value, const char* name);

/// 3 x N columns as an N x 3 float64 array (C order).
py::array_t<double> RowsArray(const Eigen::Matrix3Xd& columns);
/// A 3-vector as a float64 array of shape (3,).
py::array_t<double> VectorArray(const Eigen::Vector3d& v);

}  // namespace fcgrasp::python
