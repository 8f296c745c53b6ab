#include "apps/plan_command.h"

#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "apps/cli_util.h"
#include "apps/json.h"
#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/exact_checker.h"
#include "fcgrasp/frontend/surface.h"

namespace fcgrasp::apps {
namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string Fixed(double x, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

}  // namespace

std::string PlanUsage() {
  return "usage: fcgrasp plan [FILE | --object NAME] [options]\n"
         "Computes n-finger force-closure grasps (El-Khoury & Sahbani's sufficient test).\n"
         "input:\n"
         "  FILE                 points with outward normals: .ply (x y z nx ny nz), .pcd\n"
         "                       (x y z normal_x normal_y normal_z), .xyz (6 columns)\n"
         "  --object NAME        built-in object: sphere (default; the paper's 762 points),\n"
         "                       box, cylinder\n"
         "planner:\n"
         "  --fingers N          number of fingers, 4 to 32 (default 4)\n"
         "  --mu X               Coulomb friction coefficient, (0, 1000] (default 0.5)\n"
         "  --edges M            edges of the linearised friction cone, 3 to 128 (default 3)\n"
         "  --grasps K           number of distinct grasps to find (default 1)\n"
         "  --threshold Q        minimum basis quality of the first n-1 fingers, [0,1) (default "
         "0)\n"
         "  --alpha A            probability of testing one nth finger instead of scanning,\n"
         "                       [0,1] (default 0.5)\n"
         "  --nbpoints N         nth-finger candidates scanned per first-finger set (default 100)\n"
         "  --seed S             random seed (default 1): same seed, same grasps\n"
         "  --threads N          threads searching in parallel, 0 = all cores (default 1);\n"
         "                       the grasps do not depend on it\n"
         "  --min-distance D     minimum distance between contacts, input units (default 0)\n"
         "  --max-iterations N   first-finger sets to draw per grasp at most (default 1000000)\n"
         "  --time-limit S       seconds before giving up (default 10)\n"
         "  --allow-closing-first  do not reject first n-1 fingers that already close\n"
         "  --test NAME          nth-finger test: basis (the paper's, default) or classic\n"
         "                       (qhull hull of all wrenches, the paper's baseline)\n"
         "  --verify             re-check every grasp with the exact checker and report its\n"
         "                       epsilon (largest-ball quality)\n"
         "output:\n"
         "  --json FILE          write the plan as JSON to FILE ('-' for standard output)\n"
         "  --help               this text\n"
         "exit status: 0 grasps found, 1 none found within the limits, 2 bad input or usage\n";
}

std::string PlanToJson(const PlanReport& r) {
  const ObjectModel& object = *r.object;
  std::ostringstream j;
  j << "{\n  \"input\": " << JsonString(r.input) << ",\n"
    << "  \"points\": " << object.size() << ",\n"
    << "  \"mu\": " << JsonNumber(r.options.mu) << ",\n"
    << "  \"cone_edges\": " << r.options.cone_edges << ",\n"
    << "  \"fingers\": " << r.options.fingers << ",\n"
    << "  \"torque_reference\": " << JsonVector3(object.torque_reference()) << ",\n"
    << "  \"torque_scale\": " << JsonNumber(object.torque_scale()) << ",\n"
    << "  \"seed\": " << r.options.seed << ",\n"
    << "  \"grasps\": [";
  const auto& grasps = r.result->grasps;
  for (size_t g = 0; g < grasps.size(); ++g) {
    const Grasp& grasp = grasps[g];
    j << (g ? ",\n" : "\n") << "    { \"contacts\": [";
    for (size_t c = 0; c < grasp.contacts.size(); ++c) {
      const int i = grasp.contacts[c];
      j << (c ? ",\n" : "\n") << "        { \"index\": " << i
        << ", \"position\": " << JsonVector3(object.points().col(i))
        << ", \"normal\": " << JsonVector3(object.normals().col(i)) << ",\n          \"edges\": [";
      for (Eigen::Index e = 0; e < grasp.edges[c].cols(); ++e) {
        j << (e ? ", " : "") << JsonVector3(grasp.edges[c].col(e));
      }
      j << "] }";
    }
    j << " ],\n      \"basis_quality\": " << JsonNumber(grasp.basis_quality)
      << ", \"epsilon\": " << (g < r.epsilon.size() ? JsonNumber(r.epsilon[g]) : "null")
      << ", \"test\": " << JsonString(ToString(grasp.test)) << " }";
  }
  j << (grasps.empty() ? "],\n" : "\n  ],\n")
    << "  \"timing_ms\": { \"load\": " << JsonNumber(r.load_ms)
    << ", \"normals\": " << JsonNumber(r.normals_ms)
    << ", \"plan\": " << JsonNumber(r.result->stats.elapsed_ms) << " }\n}\n";
  return j.str();
}

int RunPlan(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::string file, object_name, json_path;
  bool verify = false;
  SynthesisOptions options;
  try {
    ArgCursor cursor(args);
    while (cursor.Next()) {
      const std::string& arg = cursor.arg();
      if (cursor.IsHelp()) {
        out << PlanUsage();
        return 0;
      } else if (arg == "--object") {
        object_name = cursor.Value();
      } else if (arg == "--fingers") {
        options.fingers = cursor.Number<int>();
      } else if (arg == "--mu") {
        options.mu = cursor.Number<double>();
      } else if (arg == "--edges") {
        options.cone_edges = cursor.Number<int>();
      } else if (arg == "--grasps") {
        options.grasps = cursor.Number<int>();
      } else if (arg == "--threshold") {
        options.quality_threshold = cursor.Number<double>();
      } else if (arg == "--alpha") {
        options.alpha = cursor.Number<double>();
      } else if (arg == "--nbpoints") {
        options.nbpoints = cursor.Number<int>();
      } else if (arg == "--seed") {
        options.seed = cursor.Number<std::uint64_t>();
      } else if (arg == "--threads") {
        options.threads = cursor.Number<int>();
      } else if (arg == "--min-distance") {
        options.min_contact_distance = cursor.Number<double>();
      } else if (arg == "--max-iterations") {
        options.max_iterations = cursor.Number<long>();
      } else if (arg == "--time-limit") {
        options.time_limit_s = cursor.Number<double>();
      } else if (arg == "--test") {
        const std::string& name = cursor.Value();
        if (name == "basis") {
          options.test = ClosureTestKind::kBasis;
        } else if (name == "classic") {
          options.test = ClosureTestKind::kClassic;
        } else {
          throw UsageError("--test: unknown test '" + name + "' (known: basis, classic)");
        }
      } else if (arg == "--verify") {
        verify = true;
      } else if (arg == "--allow-closing-first") {
        options.reject_closing_first_contacts = false;
      } else if (arg == "--json") {
        json_path = cursor.Value();
      } else if (!arg.empty() && arg[0] == '-') {
        throw UsageError("unknown option '" + arg + "'");
      } else if (file.empty()) {
        file = arg;
      } else {
        throw UsageError("more than one input file: '" + file + "' and '" + arg + "'");
      }
    }
    if (verify && options.fingers * options.cone_edges > kMaxHullWrenches) {
      throw UsageError("--verify needs the hull of fingers x edges = " +
                       std::to_string(options.fingers * options.cone_edges) +
                       " wrenches, more than the " + std::to_string(kMaxHullWrenches) +
                       " accepted");
    }
    if (!file.empty() && !object_name.empty()) {
      throw UsageError("give either a FILE or --object, not both");
    }
  } catch (const UsageError& e) {
    err << "fcgrasp plan: " << e.what() << "\n(see fcgrasp plan --help)\n";
    return 2;
  }

  const std::string input = file.empty() ? (object_name.empty() ? "sphere" : object_name) : file;
  const auto t_load = Clock::now();
  std::optional<ObjectModel> object;
  try {
    if (file.empty()) {
      object.emplace(MakeBuiltinObject(input));
    } else {
      frontend::Surface set = frontend::LoadSurface(file);
      if (set.normals.cols() == 0) {
        throw std::runtime_error(file +
                                 ": no normals (the file has positions only); export it with "
                                 "per-vertex normals or estimate them first");
      }
      try {
        object.emplace(std::move(set.points), std::move(set.normals));
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(file + ": " + e.what());
      }
    }
  } catch (const std::exception& e) {
    err << "fcgrasp plan: " << e.what() << "\n";
    return 2;
  }
  const double load_ms = MsSince(t_load);

  SynthesisResult result;
  try {
    result = PlanGrasps(*object, options);
  } catch (const std::invalid_argument& e) {
    err << "fcgrasp plan: " << e.what() << "\n";
    return 2;
  }

  PlanReport report;
  report.input = input;
  report.object = &*object;
  report.options = options;
  report.result = &result;
  report.load_ms = load_ms;
  std::vector<ExactCheckResult> exact;
  if (verify) {
    const ExactClosureChecker checker;
    for (const Grasp& g : result.grasps) {
      exact.push_back(checker.Check(GraspWrenches(*object, g)));
      report.epsilon.push_back(exact.back().epsilon);
    }
  }

  if (!json_path.empty()) {
    const std::string json = PlanToJson(report);
    if (json_path == "-") {
      out << json;
    } else {
      std::ofstream f(json_path, std::ios::binary);
      f << json;
      f.close();
      if (!f) {
        err << "fcgrasp plan: cannot write JSON to '" << json_path << "'\n";
        return 2;
      }
    }
  }

  // With --json - the JSON owns standard output, so the summary goes to standard error.
  std::ostream& summary = json_path == "-" ? err : out;
  const SynthesisStats& s = result.stats;
  summary << "fcgrasp plan: " << input << " (" << object->size() << " points), " << options.fingers
          << " fingers, mu " << options.mu << ", " << options.cone_edges << " cone edges, seed "
          << options.seed << "\n";
  summary << "found " << result.grasps.size() << " of " << options.grasps << " grasps in "
          << Fixed(s.elapsed_ms, 2) << " ms: " << s.iterations << " first-finger sets drawn, "
          << s.candidates_tested << " nth-finger candidates tested";
  if (result.stop_reason != StopReason::kFoundAll) {
    summary << " (" << Describe(result.stop_reason, options) << ")";
  }
  summary << "\n";
  // A terminal gets the first grasps; all of them go to the JSON.
  constexpr size_t kShown = 20;
  for (size_t g = 0; g < result.grasps.size(); ++g) {
    if (g == kShown) {
      summary << "  ... and " << result.grasps.size() - kShown << " more"
              << (json_path.empty() ? " (--json FILE writes them all)" : " in the JSON") << "\n";
      break;
    }
    const Grasp& grasp = result.grasps[g];
    summary << "  grasp " << g + 1 << ": contacts";
    for (int c : grasp.contacts) summary << ' ' << c;
    summary << "  basis quality " << Fixed(grasp.basis_quality, 4) << "  test "
            << ToString(grasp.test);
    if (verify) {
      summary << "  exact: " << (exact[g].force_closure ? "force closure" : "NOT FORCE CLOSURE")
              << ", epsilon " << Fixed(exact[g].epsilon, 5);
    }
    summary << "\n";
  }
  if (!json_path.empty() && json_path != "-") summary << "JSON written to " << json_path << "\n";
  for (size_t g = 0; g < exact.size(); ++g) {
    if (!exact[g].force_closure) {
      err << "fcgrasp plan: internal error: grasp " << g + 1
          << " is not force closure by the exact checker; please report it with this command\n";
      return 3;
    }
  }
  if (result.grasps.empty()) {
    summary << "no force-closure grasp found: " << Describe(result.stop_reason, options) << "\n";
    if (s.rejected_closing > 0) {
      summary << "in " << s.rejected_closing << " of " << s.iterations
              << " sets drawn an nth finger was found but the first " << options.fingers - 1
              << " fingers already closed without it: use fewer --fingers, a lower --mu, or "
                 "--allow-closing-first\n";
    } else if (2 * s.rejected_quality > s.iterations) {
      summary << s.rejected_quality << " of " << s.iterations
              << " first-finger sets were below the basis quality threshold: lower --threshold\n";
    } else {
      summary << "try a larger --time-limit or --max-iterations, or a larger --mu\n";
    }
    return 1;
  }
  return 0;
}

}  // namespace fcgrasp::apps
