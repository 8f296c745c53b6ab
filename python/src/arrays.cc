#include "arrays.h"

#include <cmath>
#include <sstream>
#include <string>
#include <utility>

namespace fcgrasp::python {
namespace {

// "(5, 3)" or "(5,)", as numpy prints a shape or strides tuple.
std::string Tuple(const py::ssize_t* values, py::ssize_t count) {
  std::ostringstream s;
  s << '(';
  for (py::ssize_t d = 0; d < count; ++d) s << (d ? ", " : "") << values[d];
  s << (count == 1 ? ",)" : ")");
  return s.str();
}

std::string Shape(const py::array& a) { return Tuple(a.shape(), a.ndim()); }
std::string Strides(const py::array& a) { return Tuple(a.strides(), a.ndim()); }

[[noreturn]] void Fail(const char* name, const std::string& problem) {
  throw py::value_error(std::string(name) + ": " + problem);
}

// An ndarray as it is, or a list converted to one (numpy picks the dtype).
py::array AsArray(const py::handle& value, const char* name) {
  if (value.is_none()) Fail(name, "expected an array, got None");
  if (py::isinstance<py::array>(value)) return py::reinterpret_borrow<py::array>(value);
  try {
    return py::module_::import("numpy").attr("asarray")(value);
  } catch (const py::error_already_set& e) {
    Fail(name, std::string("cannot be converted to an array (") + e.what() + ")");
  }
}

// Arrays are used in place when C- or Fortran-contiguous; a strided view (a[:, ::2], a.T of a
// slice) would need a hidden copy of every call, so it is an error that says how to copy once.
void RequireContiguous(const py::array& a, const char* name) {
  const int flags = py::detail::array_proxy(a.ptr())->flags;
  if (!(flags & py::detail::npy_api::NPY_ARRAY_C_CONTIGUOUS_) &&
      !(flags & py::detail::npy_api::NPY_ARRAY_F_CONTIGUOUS_)) {
    Fail(name, "array of shape " + Shape(a) + " is not contiguous (strides " + Strides(a) +
                   "): pass numpy.ascontiguousarray(" + name + ")");
  }
}

bool IsCOrder(const py::array& a) {
  return py::detail::array_proxy(a.ptr())->flags & py::detail::npy_api::NPY_ARRAY_C_CONTIGUOUS_;
}

// A dtype's byte order character ('=' native, '<' little, '>' big, '|' not applicable).
char ByteOrder(const py::dtype& d) {
  return py::detail::array_descriptor_proxy(d.ptr())->byteorder;
}

void RequireFloat64(const py::array& a, const char* name) {
  // By kind, size and byte order, not by identity: an unpickled array's float64 is another
  // dtype object of the same type.
  const py::dtype d = a.dtype();
  const char order = ByteOrder(d);
  if (!(d.kind() == 'f' && d.itemsize() == 8 && (order == '=' || order == '<' || order == '|'))) {
    Fail(name, "dtype " + std::string(py::str(a.dtype())) + ", expected float64: pass " + name +
                   ".astype(numpy.float64)");
  }
}

}  // namespace

Eigen::Matrix3Xd PointColumns(const py::handle& value, const char* name) {
  const py::array a = AsArray(value, name);
  if (a.ndim() != 2 || a.shape(1) != 3) {
    Fail(name, "expected an N x 3 array, got shape " + Shape(a));
  }
  if (a.shape(0) == 0) Fail(name, "empty array (0 x 3): no points");
  RequireFloat64(a, name);
  RequireContiguous(a, name);
  const Eigen::Index n = a.shape(0);
  if (IsCOrder(a)) {
    // N x 3 in C order is the library's 3 x N column-major layout: one copy, no reordering.
    return Eigen::Map<const Eigen::Matrix3Xd>(static_cast<const double*>(a.data()), 3, n);
  }
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3>>(
             static_cast<const double*>(a.data()), n, 3)
      .transpose();
}

namespace {

// N numbers (a list or an array), or an empty vector for None.
Eigen::VectorXd PerPoint(const py::handle& value, const char* name, Eigen::Index n) {
  if (value.is_none()) return Eigen::VectorXd();
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a || a.ndim() != 1 || a.shape(0) != n) {
    Fail(name, "expected " + std::to_string(n) + " numbers, one per point" +
                   (a ? ", got shape " + Shape(a) : std::string()));
  }
  return Eigen::Map<const Eigen::VectorXd>(a.data(), n);
}

}  // namespace

ObjectModel ModelFromArrays(const py::handle& points, const py::handle& normals,
                            const py::handle& torque_reference, const py::handle& torque_scale,
                            const py::handle& normal_error_deg,
                            const py::handle& orientation_confidence,
                            const py::handle& observed) {
  Eigen::Matrix3Xd p = PointColumns(points, "points");
  Eigen::Matrix3Xd n = PointColumns(normals, "normals");
  if (p.cols() != n.cols()) {
    throw py::value_error("normals: " + std::to_string(n.cols()) + " normals for " +
                          std::to_string(p.cols()) + " points");
  }
  ObjectModelOptions options;
  options.torque_reference = OptionalVector3(torque_reference, "torque_reference");
  if (!torque_scale.is_none()) {
    try {
      options.torque_scale = torque_scale.cast<double>();
    } catch (const py::cast_error&) {
      Fail("torque_scale",
           "expected a number, got " + std::string(py::str(torque_scale.get_type())));
    }
  }
  NormalUncertainty uncertainty;
  uncertainty.error = PerPoint(normal_error_deg, "normal_error_deg", p.cols()) *
                      (3.14159265358979323846 / 180);
  uncertainty.orientation_confidence =
      PerPoint(orientation_confidence, "orientation_confidence", p.cols());
  if (!observed.is_none()) {
    const auto a = py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(observed);
    if (!a || a.ndim() != 1 || a.shape(0) != p.cols()) {
      Fail("observed", "expected " + std::to_string(p.cols()) + " booleans, one per point" +
                           (a ? ", got shape " + Shape(a) : std::string()));
    }
    options.observed.assign(a.data(), a.data() + a.shape(0));
  }
  py::gil_scoped_release release;
  return ObjectModel(std::move(p), std::move(n), options, uncertainty);
}

std::optional<Eigen::Vector3d> OptionalVector3(const py::handle& value, const char* name) {
  if (value.is_none()) return std::nullopt;
  py::array a = AsArray(value, name);
  if (a.ndim() != 1 || a.shape(0) != 3) Fail(name, "expected 3 numbers, got shape " + Shape(a));
  // By kind, size and byte order, not by identity: an unpickled array's float64 is another
  // dtype object of the same type.
  const py::dtype d = a.dtype();
  const char order = ByteOrder(d);
  if (!(d.kind() == 'f' && d.itemsize() == 8 && (order == '=' || order == '<' || order == '|'))) {
    a = py::array_t<double, py::array::forcecast>::ensure(a);
    if (!a) Fail(name, "expected 3 numbers");
  }
  Eigen::Vector3d v;
  const char* base = static_cast<const char*>(a.data());
  for (int i = 0; i < 3; ++i) v(i) = *reinterpret_cast<const double*>(base + i * a.strides(0));
  return v;
}

ContactRows ContactIndexRows(const py::handle& value, const char* name, int points) {
  py::array a = AsArray(value, name);
  if (a.ndim() == 1) a = a.reshape({py::ssize_t{1}, a.shape(0)});
  if (a.ndim() != 2) Fail(name, "expected a K x n array of point indices, got shape " + Shape(a));
  if (a.shape(0) == 0 || a.shape(1) == 0) {
    Fail(name, "empty array " + Shape(a) + ": no contacts");
  }
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u') {
    Fail(name, "dtype " + std::string(py::str(a.dtype())) + ", expected integer point indices");
  }
  RequireContiguous(a, name);
  const auto rows = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
  ContactRows out = Eigen::Map<const ContactRows>(rows.data(), a.shape(0), a.shape(1));
  for (Eigen::Index r = 0; r < out.rows(); ++r) {
    for (Eigen::Index c = 0; c < out.cols(); ++c) {
      if (out(r, c) < 0 || out(r, c) >= points) {
        Fail(name, "[" + std::to_string(r) + ", " + std::to_string(c) +
                       "] = " + std::to_string(out(r, c)) + " is not a point index (there are " +
                       std::to_string(points) + " points)");
      }
    }
  }
  return out;
}

std::vector<int> IndexList(const py::handle& value, const char* name, int points) {
  if (value.is_none()) return {};
  const py::array a = AsArray(value, name);
  if (a.ndim() != 1) Fail(name, "expected a 1-D array of point indices, got shape " + Shape(a));
  const ContactRows row = ContactIndexRows(a, name, points);
  return std::vector<int>(row.data(), row.data() + row.size());
}

WrenchSets WrenchArrays(const py::handle& value, const char* name) {
  const py::array a = AsArray(value, name);
  WrenchSets out;
  if (a.ndim() == 3) {
    out.batch = true;
  } else if (a.ndim() != 2) {
    Fail(name, "expected a 6 x k wrench matrix or a B x 6 x k batch, got shape " + Shape(a));
  }
  const int d = out.batch ? 1 : 0;
  if (a.shape(d) != 6) {
    Fail(name, "expected 6 rows (force; torque / rho) per wrench matrix, got shape " + Shape(a));
  }
  if (a.shape(d + 1) == 0 || (out.batch && a.shape(0) == 0)) {
    Fail(name, "empty array " + Shape(a) + ": no wrenches");
  }
  RequireFloat64(a, name);
  RequireContiguous(a, name);
  const py::ssize_t sets = out.batch ? a.shape(0) : 1;
  const py::ssize_t k = a.shape(d + 1);
  out.sets.resize(sets);
  const char* base = static_cast<const char*>(a.data());
  for (py::ssize_t b = 0; b < sets; ++b) {
    WrenchMatrix& w = out.sets[b];
    w.resize(6, k);
    const char* set = base + (out.batch ? b * a.strides(0) : 0);
    for (py::ssize_t j = 0; j < k; ++j) {
      for (int i = 0; i < 6; ++i) {
        w(i, j) = *reinterpret_cast<const double*>(set + i * a.strides(d) + j * a.strides(d + 1));
        // A NaN or infinite wrench decides nothing (it gave 0.0 and False before).
        if (!std::isfinite(w(i, j))) {
          std::ostringstream where;
          where << "entry [";
          if (out.batch) where << b << ", ";
          where << i << ", " << j << "] is " << w(i, j) << ": wrenches must be finite";
          Fail(name, where.str());
        }
      }
    }
  }
  return out;
}

py::array_t<double> RowsArray(const Eigen::Matrix3Xd& columns) {
  py::array_t<double> out({static_cast<py::ssize_t>(columns.cols()), py::ssize_t{3}});
  Eigen::Map<Eigen::Matrix3Xd>(out.mutable_data(), 3, columns.cols()) = columns;
  return out;
}

py::array_t<double> VectorArray(const Eigen::Vector3d& v) {
  py::array_t<double> out(py::ssize_t{3});
  for (int i = 0; i < 3; ++i) out.mutable_at(i) = v(i);
  return out;
}

}  // namespace fcgrasp::python
