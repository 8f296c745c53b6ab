// fcgrasp.check, epsilon and is_force_closure: exact verdicts (FilteredClosureChecker, or the
// exact checker itself) and the double LP on numpy arrays, many sets per call, with the GIL
// released and the sets shared between threads.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "arrays.h"
#include "bindings.h"
#include "fcgrasp/exact_checker.h"
#include "fcgrasp/filtered_checker.h"
#include "fcgrasp/friction_cone.h"
#include "fcgrasp/lp_closure_test.h"
#include "fcgrasp/object_model.h"

namespace fcgrasp::python {
namespace {

/// What check() returns, one entry per contact set.
struct CheckResult {
  py::array_t<bool> force_closure;
  py::array_t<double> epsilon;
  py::array_t<std::int32_t> rank;
};

// Calls work(i) for i in [0, count) on `threads` threads (0: one per hardware thread); the first
// exception of any thread is rethrown here, after all have stopped.
void ParallelFor(std::int64_t count, int threads, const std::function<void(std::int64_t)>& work) {
  if (threads < 0) throw py::value_error("threads: must be >= 0, got " + std::to_string(threads));
  if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = static_cast<int>(std::min<std::int64_t>(threads, std::max<std::int64_t>(count, 1)));
  std::atomic<std::int64_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;
  std::exception_ptr error;
  auto run = [&] {
    // Blocks of 64 sets: few atomic operations, and still balanced between threads.
    constexpr std::int64_t kBlock = 64;
    try {
      for (std::int64_t begin; !failed && (begin = next.fetch_add(kBlock)) < count;) {
        for (std::int64_t i = begin; i < std::min(count, begin + kBlock); ++i) work(i);
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(run);
  run();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

CheckResult Check(const py::object& points_or_object, const py::object& normals_or_contacts,
                  const py::object& contacts_or_none, double mu, int edges,
                  py::object torque_reference, py::object torque_scale, int threads,
                  bool compute_epsilon, bool exact_epsilon) {
  // check(obj, contacts): the loaded object's second argument is the contacts.
  const bool loaded = py::isinstance<LoadedObject>(points_or_object);
  const py::object& contacts = loaded && contacts_or_none.is_none() ? normals_or_contacts
                                                                      : contacts_or_none;
  if (contacts.is_none()) throw py::type_error("check(): contacts missing (K x n point indices)");
  const Inputs in = Unpack("check", points_or_object,
                           loaded && contacts_or_none.is_none() ? py::object(py::none())
                                                                : normals_or_contacts,
                           {{"torque_reference", &torque_reference},
                            {"torque_scale", &torque_scale}});
  const py::object& points = in.points;
  const py::object& normals = in.normals;
  const FrictionCone cone(mu, edges);
  const ObjectModel object = ModelFromArrays(points, normals, torque_reference, torque_scale);
  const ContactRows rows = ContactIndexRows(contacts, "contacts", object.size());
  const Eigen::Index k = rows.rows();
  const Eigen::Index fingers = rows.cols();
  if (compute_epsilon && fingers * edges > kMaxHullWrenches) {
    throw py::value_error("contacts: " + std::to_string(fingers) + " contacts x " +
                          std::to_string(edges) + " edges = " + std::to_string(fingers * edges) +
                          " wrenches, more than the " + std::to_string(kMaxHullWrenches) +
                          " epsilon's hull takes (pass epsilon=False for the verdict alone)");
  }

  CheckResult out;
  out.force_closure = py::array_t<bool>(k);
  out.epsilon = py::array_t<double>(k);
  out.rank = py::array_t<std::int32_t>(k);
  bool* verdict = out.force_closure.mutable_data();
  double* epsilon = out.epsilon.mutable_data();
  std::int32_t* rank = out.rank.mutable_data();
  ExactCheckOptions options;
  options.compute_epsilon = compute_epsilon;
  const FilteredClosureChecker filtered(options);
  const ExactClosureChecker exact(options);
  const bool use_exact = compute_epsilon && exact_epsilon;
  py::gil_scoped_release release;
  ParallelFor(k, threads, [&](std::int64_t r) {
    // Per thread, not per set: the allocation was a tenth of a 12-wrench check.
    thread_local WrenchMatrix w;
    thread_local Eigen::Matrix3Xd forces;
    w.resize(6, fingers * edges);
    forces.resize(3, edges);
    for (Eigen::Index c = 0; c < fingers; ++c) {
      const int i = static_cast<int>(rows(r, c));
      cone.Edges(object.normals().col(i), &forces);
      for (int e = 0; e < edges; ++e) w.col(c * edges + e) = object.WrenchAt(i, forces.col(e));
    }
    const ExactCheckResult result = use_exact ? exact.Check(w) : filtered.Check(w);
    verdict[r] = result.force_closure;
    epsilon[r] = result.epsilon;
    rank[r] = result.rank;
  });
  return out;
}

// One verdict or epsilon per wrench set; a scalar for a 6 x k matrix, an array for a batch.
template <typename T, typename F>
py::object PerSet(const py::object& wrenches, int threads, F&& decide) {
  const WrenchSets input = WrenchArrays(wrenches, "wrenches");
  const auto count = static_cast<py::ssize_t>(input.sets.size());
  py::array_t<T> out(count);
  T* values = out.mutable_data();
  {
    py::gil_scoped_release release;
    ParallelFor(count, threads, [&](std::int64_t i) { values[i] = decide(input.sets[i]); });
  }
  if (!input.batch) return py::cast(values[0]);
  return std::move(out);
}

}  // namespace

void DefineCheck(py::module_& m) {
  py::class_<CheckResult>(m, "CheckResult", "check()'s exact verdicts, one per contact set.")
      .def_readonly("force_closure", &CheckResult::force_closure,
                    "K bool: the wrenches positively span R^6 (prop. 1-2), decided in exact "
                    "arithmetic on the doubles")
      .def_readonly("epsilon", &CheckResult::epsilon,
                    "K float64: radius of the largest origin-centred ball inside the wrench hull "
                    "(Ferrari-Canny); 0 when not force closure")
      .def_readonly("rank", &CheckResult::rank, "K int32: exact rank of each wrench set")
      .def("__len__", [](const CheckResult& r) { return r.force_closure.shape(0); })
      .def("__repr__", [](const CheckResult& r) {
        const bool* v = r.force_closure.data();
        const auto n = r.force_closure.shape(0);
        return "<fcgrasp.CheckResult: " + std::to_string(std::count(v, v + n, true)) + " of " +
               std::to_string(n) + " force closure>";
      });

  m.def("check", &Check, py::arg("points"), py::arg("normals") = py::none(),
        py::arg("contacts") = py::none(), py::kw_only(),
        py::arg("mu") = 0.5, py::arg("edges") = 3, py::arg("torque_reference") = py::none(),
        py::arg("torque_scale") = py::none(), py::arg("threads") = 1, py::arg("epsilon") = true,
        py::arg("exact_epsilon") = false,
        R"doc(Decide force closure exactly for each row of a K x n contact array.

Each contact i gets the m-edge pyramid inscribed in its Coulomb cone of coefficient mu (edges
f_j = -n_i + mu (cos t_j t1 + sin t_j t2), section III-A) and the primitive wrenches
(f; (p_i - c) x f / rho) of section III-B; the grasp is force closure when these n m wrenches positively
span R^6 (prop. 1-2). The verdict is exact: the hull's facets are enumerated in double precision
(FilteredClosureChecker) when every decision clears a margin a million times its round-off, and
by CGAL's exact 6D triangulation otherwise. epsilon, the smallest origin-facet distance
(Ferrari-Canny), is then the double-precision minimum, within about 1e-10 relative of the
exactly rounded one; exact_epsilon=True computes it as `fcgrasp check` and `plan --verify` do (CGAL, exact
rationals near the minimum), bit for bit, about 30 times slower.

points, normals: N x 3 float64 arrays; contacts: K x n integer point indices (a 1-D array is
one set). The torque reference and scale default to those plan() uses for the same points; or
check(obj, contacts) on the object load() returned, with its report's torque reference and
scale, as `fcgrasp plan --verify` checks.
threads: the sets are shared between this many threads (0: all cores), with the GIL released.
epsilon=False gives the verdicts alone, faster.)doc");

  m.def(
      "epsilon",
      [](const py::object& wrenches, int threads, bool exact) {
        if (exact) {
          const ExactClosureChecker checker;
          return PerSet<double>(wrenches, threads,
                                [&](const WrenchMatrix& w) { return checker.Check(w).epsilon; });
        }
        const FilteredClosureChecker checker;
        return PerSet<double>(wrenches, threads,
                              [&](const WrenchMatrix& w) { return checker.Check(w).epsilon; });
      },
      py::arg("wrenches"), py::kw_only(), py::arg("threads") = 1, py::arg("exact") = false,
      R"doc(Ferrari-Canny epsilon of raw wrenches, exactly.

wrenches: a 6 x k float64 matrix (one wrench per column: force; torque / rho), or a B x 6 x k
batch. Gives the radius of the largest origin-centred ball inside their convex hull, 0 when the
set is not force closure: a float, or an array of B floats. As in check(): the minimum over the
facets in double precision, or with exact=True the exact minimum rounded once (CGAL).)doc");

  m.def(
      "is_force_closure",
      [](const py::object& wrenches, bool exact, int threads) {
        if (exact) {
          ExactCheckOptions options;
          options.compute_epsilon = false;
          const FilteredClosureChecker checker(options);
          return PerSet<bool>(wrenches, threads, [&](const WrenchMatrix& w) {
            return checker.Check(w).force_closure;
          });
        }
        return PerSet<bool>(wrenches, threads,
                            [](const WrenchMatrix& w) { return LpClosureTest(w).force_closure; });
      },
      py::arg("wrenches"), py::kw_only(), py::arg("exact") = true, py::arg("threads") = 1,
      R"doc(Do raw wrenches positively span R^6 (force closure, prop. 1-2)?

wrenches: a 6 x k float64 matrix or a B x 6 x k batch. exact=True gives the exact verdict (a
double-precision hull whose decisions all clear their round-off, CGAL's exact 6D hull when one
does not); exact=False solves the closure LP max t s.t. sum l_i w_i = 0, sum l_i = 1,
l_i >= t in double precision, a few microseconds per set, and reports boundary cases as not
force closure. Gives a bool, or an array of B bools.)doc");
}

}  // namespace fcgrasp::python
