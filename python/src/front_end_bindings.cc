// fcgrasp.load and builtin_object: the front end (files, meshes, scans) and the built-in
// objects, giving the planner's points and normals as arrays.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "arrays.h"
#include "bindings.h"
#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/frontend/cloud_pipeline.h"
#include "fcgrasp/frontend/surface.h"

namespace fcgrasp::python {
namespace {

template <typename Enum>
Enum Choice(const std::string& name, const std::string& value,
            const std::vector<std::pair<const char*, Enum>>& known) {
  std::string names;
  for (const auto& [text, choice] : known) {
    if (value == text) return choice;
    names += (names.empty() ? "" : ", ") + std::string(text);
  }
  throw py::value_error(name + ": unknown choice '" + value + "' (known: " + names + ")");
}

// A path, a path-like object, or a sequence of them (registered views of one object).
std::vector<std::string> Paths(const py::object& value) {
  const py::module_ os = py::module_::import("os");
  if (py::isinstance<py::str>(value) || py::hasattr(value, "__fspath__")) {
    return {os.attr("fsdecode")(value).cast<std::string>()};
  }
  if (!py::isinstance<py::sequence>(value)) {
    throw py::value_error("path: expected a file path or a list of them, got " +
                          std::string(py::str(value.get_type())));
  }
  std::vector<std::string> paths;
  for (const py::handle item : value)
    paths.push_back(os.attr("fsdecode")(item).cast<std::string>());
  if (paths.empty()) throw py::value_error("path: empty list of files");
  return paths;
}

void RequireExisting(const std::vector<std::string>& paths) {
  const py::object exists = py::module_::import("os.path").attr("exists");
  for (const std::string& p : paths) {
    if (!exists(p).cast<bool>()) {
      PyErr_SetObject(PyExc_FileNotFoundError,
                      py::make_tuple(ENOENT, "No such file or directory", p).ptr());
      throw py::error_already_set();
    }
  }
}

LoadedObject Load(const py::object& path, const std::string& normals, const std::string& orientation,
               const py::object& viewpoint, int normal_k, double normal_radius, bool keep_outliers,
               bool remove_plane, double plane_distance, const std::string& cluster,
               const py::object& cluster_near, double cluster_tolerance, int mesh_samples,
               const py::object& crop_box, const py::object& crop_sphere,
               const py::object& crop_indices, double flat_fraction, int points, std::uint64_t seed,
               int threads, bool normal_confidence, double noise, const std::string& complete,
               const py::object& up, double table_clearance, bool full_object) {
  using frontend::ClusterChoice;
  using frontend::NormalOrientation;
  using frontend::NormalSource;
  frontend::PipelineOptions o;
  o.normals = Choice<NormalSource>("normals", normals,
                                   {{"auto", NormalSource::kAuto},
                                    {"file", NormalSource::kFile},
                                    {"faces", NormalSource::kFaces},
                                    {"estimate", NormalSource::kEstimate}});
  o.orientation = Choice<NormalOrientation>("orientation", orientation,
                                            {{"auto", NormalOrientation::kAuto},
                                             {"viewpoint", NormalOrientation::kViewpoint},
                                             {"outward", NormalOrientation::kOutward},
                                             {"keep", NormalOrientation::kKeep}});
  o.normal_confidence = normal_confidence;
  if (!(noise >= 0 && std::isfinite(noise))) {
    throw py::value_error("noise: must be finite and >= 0, got " + std::to_string(noise));
  }
  o.noise = noise;
  o.viewpoint = OptionalVector3(viewpoint, "viewpoint");
  o.complete = Choice<frontend::Completion>("complete", complete,
                                            {{"default", frontend::Completion::kDefault},
                                             {"none", frontend::Completion::kNone},
                                             {"symmetry", frontend::Completion::kSymmetry},
                                             {"primitive", frontend::Completion::kPrimitive},
                                             {"auto", frontend::Completion::kAuto}});
  o.up = OptionalVector3(up, "up");
  o.table_clearance = table_clearance;
  o.keep_object_points = full_object;
  o.normal_neighbours = normal_k;
  o.normal_radius = normal_radius;
  o.remove_outliers = !keep_outliers;
  o.remove_plane = remove_plane;
  o.plane_distance = plane_distance;
  o.cluster = Choice<ClusterChoice>("cluster", cluster,
                                    {{"none", ClusterChoice::kNone},
                                     {"largest", ClusterChoice::kLargest},
                                     {"nearest", ClusterChoice::kNearest}});
  if (const auto near = OptionalVector3(cluster_near, "cluster_near")) {
    o.cluster_near = *near;
    if (o.cluster == ClusterChoice::kNone) o.cluster = ClusterChoice::kNearest;
  }
  o.cluster_tolerance = cluster_tolerance;
  o.mesh_samples = mesh_samples;
  if (!crop_box.is_none()) {
    const auto numbers =
        py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(crop_box);
    if (!numbers) throw py::value_error("crop_box: expected 2 x 3 numbers (min, max corners)");
    const Eigen::Matrix3Xd corners = PointColumns(numbers, "crop_box");
    if (corners.cols() != 2) throw py::value_error("crop_box: expected 2 x 3 corners (min, max)");
    if (!(corners.col(0).array() <= corners.col(1).array()).all()) {
      throw py::value_error("crop_box: the minimum corner exceeds the maximum");
    }
    o.crop_box = std::make_pair(Eigen::Vector3d(corners.col(0)), Eigen::Vector3d(corners.col(1)));
  }
  if (!crop_sphere.is_none()) {
    const auto sphere = crop_sphere.cast<std::pair<py::object, double>>();
    o.crop_sphere =
        std::make_pair(*OptionalVector3(sphere.first, "crop_sphere centre"), sphere.second);
    if (!(sphere.second > 0)) throw py::value_error("crop_sphere: the radius must be > 0");
  }
  if (!crop_indices.is_none()) {
    // Indices of the file, checked by the front end against its own point count.
    const ContactRows row = ContactIndexRows(crop_indices, "crop_indices", 2147483647);
    o.crop_indices.assign(row.data(), row.data() + row.size());
  }
  o.flat_fraction = flat_fraction;
  o.target_points = points;
  o.seed = seed;
  o.threads = threads;

  const std::vector<std::string> files = Paths(path);
  RequireExisting(files);
  frontend::PreparedObject prepared;
  {
    py::gil_scoped_release release;
    std::vector<frontend::Surface> views;
    for (const std::string& f : files) views.push_back(frontend::LoadSurface(f));
    try {
      prepared = frontend::PrepareViews(views, o);
    } catch (const std::invalid_argument& e) {
      // As the tool says it: the input, then the problem.
      throw std::invalid_argument(files[0] + ": " + e.what());
    } catch (const frontend::UngraspableObject& e) {
      throw frontend::UngraspableObject(files[0] + ": " + e.what());
    }
  }
  const frontend::PipelineReport& r = prepared.report;
  py::dict report;
  report["input_points"] = r.input_points;
  report["finite_points"] = r.finite_points;
  report["plane_removed"] = r.plane_inliers;
  report["clusters"] = r.clusters;
  report["outliers"] = r.outliers;
  report["object_points"] = r.object_points;
  report["region_points"] = r.region_points;
  report["output_points"] = r.output_points;
  report["normals"] = r.normals;
  report["single_view"] = r.single_view;
  report["downsample_leaf"] = r.downsample_leaf;
  report["normals_ms"] = r.normals_ms;
  report["total_ms"] = r.total_ms;
  py::dict stages;  // each step's time, in the order they ran (dicts keep it)
  for (const frontend::PipelineReport::StageTime& t : r.stages) stages[t.name.c_str()] = t.ms;
  report["stage_ms"] = stages;
  report["torque_reference"] = VectorArray(prepared.torque_reference);
  report["torque_scale"] = prepared.torque_scale;
  report["source_index"] = py::array_t<std::int64_t>(
      static_cast<py::ssize_t>(prepared.source_index.size()),
      std::vector<std::int64_t>(prepared.source_index.begin(), prepared.source_index.end()).data());
  report["curvature"] = py::array_t<double>(static_cast<py::ssize_t>(prepared.curvature.size()),
                                            prepared.curvature.data());
  const Eigen::VectorXd error_deg = prepared.uncertainty.error * (180 / 3.14159265358979323846);
  report["normal_error_deg"] =
      py::array_t<double>(static_cast<py::ssize_t>(error_deg.size()), error_deg.data());
  report["orientation_confidence"] =
      py::array_t<double>(static_cast<py::ssize_t>(prepared.uncertainty.orientation_confidence.size()),
                          prepared.uncertainty.orientation_confidence.data());
  report["noise"] = r.noise;
  report["file_normals_disagreeing"] = r.file_normals_disagreeing;
  report["file_normals_reoriented"] = r.file_normals_reoriented;
  report["file_normals_checked"] = r.file_normals_checked;
  report["completion"] = r.completion;
  report["predicted_points"] = r.predicted_points;
  report["completion_free_space"] = r.completion_free_space;
  report["completion_candidates"] = r.completion_candidates;
  report["completion_reason"] = r.completion_reason;
  report["table_clearance_excluded"] = r.table_clearance_excluded;
  if (r.table) {
    py::array_t<double> plane(4);
    for (py::ssize_t i = 0; i < 4; ++i) plane.mutable_at(i) = (*r.table)(i);
    report["table"] = plane;
  } else {
    report["table"] = py::none();
  }
  if (full_object) report["full_object"] = RowsArray(prepared.object_points);
  {
    py::array_t<bool> observed(static_cast<py::ssize_t>(prepared.observed.size()));
    for (size_t i = 0; i < prepared.observed.size(); ++i) {
      observed.mutable_at(static_cast<py::ssize_t>(i)) = prepared.observed[i];
    }
    report["observed"] = observed;
  }
  return LoadedObject{RowsArray(prepared.points), RowsArray(prepared.normals), report};
}

}  // namespace

Inputs Unpack(const char* function, const py::object& points, const py::object& normals,
              std::initializer_list<std::pair<const char*, py::object*>> defaults) {
  if (!py::isinstance<LoadedObject>(points)) {
    if (normals.is_none()) {
      throw py::type_error(std::string(function) +
                           "(): normals missing: pass points and normals (N x 3 each), or the "
                           "object load() returned");
    }
    return {points, normals};
  }
  if (!normals.is_none()) {
    throw py::type_error(std::string(function) +
                         "(): the loaded object carries its own normals: pass it alone, or "
                         "its points and normals");
  }
  const LoadedObject& object = points.cast<const LoadedObject&>();
  for (const auto& [key, value] : defaults) {
    if (value->is_none()) *value = object.Get(key);
  }
  return {object.points, object.normals};
}

void DefineFrontEnd(py::module_& m) {
  py::class_<LoadedObject>(
      m, "LoadedObject",
      "What load() returns: the planner's points and normals and the front end's report. "
      "plan(obj) and check(obj, contacts) take it as it is, with the report's torque "
      "reference and scale, normal error bounds, orientation confidence and observed flags "
      "(with hand=, also its table, and its full_object as the obstacle when load() was given "
      "full_object=True, as the tool's --hand plans); a keyword passed explicitly (not None) "
      "wins. It "
      "unpacks as the tuple (points, normals, report) that load() used to return.")
      .def_readonly("points", &LoadedObject::points, "N x 3 float64: the planner's points")
      .def_readonly("normals", &LoadedObject::normals, "N x 3 float64: their outward unit normals")
      .def_readonly("report", &LoadedObject::report,
                    "dict: what each front-end step did (load()'s documentation lists the keys)")
      .def_property_readonly(
          "torque_reference", [](const LoadedObject& o) { return o.Get("torque_reference"); },
          "the tool's torque reference c for this file: (3,)")
      .def_property_readonly(
          "torque_scale", [](const LoadedObject& o) { return o.Get("torque_scale"); },
          "the tool's torque scale rho for this file")
      .def_property_readonly(
          "normal_error_deg", [](const LoadedObject& o) { return o.Get("normal_error_deg"); },
          "N: each normal's error bound, degrees")
      .def_property_readonly(
          "orientation_confidence",
          [](const LoadedObject& o) { return o.Get("orientation_confidence"); },
          "N: the chance that each normal points to its own side")
      .def_property_readonly(
          "observed", [](const LoadedObject& o) { return o.Get("observed"); },
          "N bool: seen (True) or predicted by a completion (False)")
      .def_property_readonly(
          "table", [](const LoadedObject& o) { return o.Get("table"); },
          "the removed table plane (nx, ny, nz, d), n towards the object, or None")
      .def_property_readonly(
          "full_object", [](const LoadedObject& o) { return o.Get("full_object"); },
          "with load(..., full_object=True): M x 3, the object at full resolution; None otherwise")
      .def("__len__", [](const LoadedObject&) { return 3; })
      .def(
          "__getitem__",
          [](const LoadedObject& o, py::ssize_t i) -> py::object {
            const py::ssize_t k = i < 0 ? i + 3 : i;
            if (k >= 0 && k < 3) return o.Tuple()[k];
            throw py::index_error("LoadedObject index out of range: " + std::to_string(i) +
                                  " (it unpacks as points, normals, report)");
          },
          py::arg("index"))
      .def(
          "__getitem__",
          [](const LoadedObject& o, const py::slice& range) -> py::object {
            return o.Tuple()[range];
          },
          py::arg("index"))
      .def("__iter__",
           [](const LoadedObject& o) {
             return py::iter(o.Tuple());
           })
      // Pickled as the tuple it unpacks to (multiprocessing, caches), rebuilt as itself.
      .def(py::pickle(
          [](const LoadedObject& o) { return o.Tuple(); },
          [](const py::tuple& t) {
            if (t.size() != 3) {
              throw py::value_error("LoadedObject: expected (points, normals, report)");
            }
            return LoadedObject{t[0], t[1], t[2].cast<py::dict>()};
          }))
      .def("__repr__", [](const LoadedObject& o) {
        return "<fcgrasp.LoadedObject: " + std::to_string(py::len(o.points)) + " points, " +
               py::str(o.Get("completion")).cast<std::string>() + " completion>";
      });

  m.def(
      "load", &Load, py::arg("path"), py::kw_only(), py::arg("normals") = "auto",
      py::arg("orientation") = "auto", py::arg("viewpoint") = py::none(), py::arg("normal_k") = 100,
      py::arg("normal_radius") = 0.0, py::arg("keep_outliers") = false,
      py::arg("remove_plane") = false, py::arg("plane_distance") = 0.0, py::arg("cluster") = "none",
      py::arg("cluster_near") = py::none(), py::arg("cluster_tolerance") = 0.0,
      py::arg("mesh_samples") = 0, py::arg("crop_box") = py::none(),
      py::arg("crop_sphere") = py::none(), py::arg("crop_indices") = py::none(),
      py::arg("flat_fraction") = 1.0, py::arg("points") = 3000, py::arg("seed") = 1,
      py::arg("threads") = 0, py::arg("normal_confidence") = true, py::arg("noise") = 0.0,
      py::arg("complete") = "default", py::arg("up") = py::none(),
      py::arg("table_clearance") = frontend::PipelineOptions{}.table_clearance,
      py::arg("full_object") = false,
      R"doc(Read a mesh or a point cloud and prepare the planner's points, as `fcgrasp plan FILE` does.

path: a file (.pcd, .ply, .obj, .stl, .off, .xyz/.txt/.pts), or a list of registered views of
one object. The options are the front end options of `fcgrasp plan` (--normals, --orientation,
--remove-plane, --cluster, --crop-*, --flat-fraction, --points, ...), with underscores.
Returns a LoadedObject: N x 3 float64 points and outward unit normals, and a report, a dict of
what each step did. plan(obj) and check(obj, contacts) take it as it is and plan as the tool does
on the same file: with the report's torque_reference and torque_scale, and its normal_error_deg
and orientation_confidence, which narrow each contact's cone. It unpacks as the tuple
(points, normals, report) that load() used to return. The report also holds source_index
(each point's index in the file) and curvature. complete="default" (as the tool) completes a single view
that has a support (remove_plane=True or up=(x, y, z)) with "auto", and plans everything else as
given; "symmetry"|"primitive"|"auto" ask for that completion (`--complete`), "none" turns it off.
The report's `completion_reason` says which was chosen and why, and its `observed` (N booleans)
tells plan() which points were predicted. Its `table` is the removed plane (nx, ny, nz, d), n
pointing to the object's side, or None; full_object=True adds `full_object`, the object at
full resolution (completed points included): plan(..., hand=, table=, obstacles=) keeps the hand
above the one and clear of the other, as the tool and the nodelet do. A view that an asked-for completion cannot explain, or
an object too flat to grasp above the table clearance, raises RuntimeError naming the figures.
Raises FileNotFoundError for a missing file, and ValueError naming the problem
and the offending value on a malformed file or bad options.)doc");

  m.def(
      "builtin_object",
      [](const std::string& name) {
        const ObjectModel object = MakeBuiltinObject(name);
        return py::make_tuple(RowsArray(object.points()), RowsArray(object.normals()));
      },
      py::arg("name") = "sphere",
      R"doc(A built-in object as (points, normals), N x 3 each: "sphere" (the paper's 762 points,
radius 0.05 m), "box" or "cylinder", as `fcgrasp plan --object NAME` uses them.)doc");
}

}  // namespace fcgrasp::python
