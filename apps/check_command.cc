#include "apps/check_command.h"

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "cli/arguments.h"
#include "cli/option_table.h"
#include "cli/json.h"
#include "cli/output_file.h"
#include "fcgrasp/exact_checker.h"
#include "fcgrasp/friction_cone.h"
#include "fcgrasp/tolerances.h"
#include "fcgrasp/wrench.h"

namespace fcgrasp::apps {
namespace {

using cli::OptionTable;
using cli::NumberText;
using cli::Require;
using cli::RequireWritable;
using cli::UsageError;
using cli::Vector3Json;
using cli::Vector3Text;
using cli::WriteFile;
using nlohmann::json;
using nlohmann::ordered_json;

[[noreturn]] void WrongType(const json& v, const char* expected, const std::string& where) {
  throw std::runtime_error(where + ": expected a JSON " + expected + ", found " + v.type_name());
}

// Member `key` of an object, naming the JSON path of any problem.
const json& Member(const json& v, const std::string& key, const std::string& where) {
  if (!v.is_object()) WrongType(v, "object", where);
  const auto it = v.find(key);
  if (it == v.end()) throw std::runtime_error(where + ": missing JSON member \"" + key + "\"");
  return *it;
}

bool Has(const json& v, const std::string& key) { return v.is_object() && v.contains(key); }

double Number(const json& v, const std::string& where) {
  if (!v.is_number()) WrongType(v, "number", where);
  return v.get<double>();
}

const json& Array(const json& v, const std::string& where) {
  if (!v.is_array()) WrongType(v, "array", where);
  return v;
}

Eigen::Vector3d Vector3(const json& v, const std::string& where) {
  const json& items = Array(v, where);
  if (items.size() != 3) {
    throw std::runtime_error(where + ": expected 3 numbers, found " + std::to_string(items.size()));
  }
  Eigen::Vector3d x;
  for (int i = 0; i < 3; ++i) {
    x(i) = Number(items[i], where + "[" + std::to_string(i) + "]");
    if (!std::isfinite(x(i))) throw std::runtime_error(where + ": non-finite value");
  }
  return x;
}

struct Contact {
  Eigen::Vector3d position;
  Eigen::Vector3d normal;
  Eigen::Matrix3Xd edges;  // empty: build from mu and cone_edges
};

}  // namespace

namespace {

// check's options, acting on these.
struct CheckArguments {
  std::string file, json_path;
  std::optional<double> mu_override;
  std::optional<int> edges_override;
};

OptionTable CheckTable(CheckArguments& a) {
  OptionTable t(
      "usage: fcgrasp check FILE.json [options]",
      "Decides force closure exactly for every grasp of a plan file (the JSON `fcgrasp plan\n"
      "--json` writes) and reports epsilon (largest-ball quality) and the exact LP margin.\n"
      "Contacts need position and normal; edges are used when present, else built from\n"
      "mu and cone_edges. Without torque_reference/torque_scale in the file the centroid of\n"
      "the contacts and their largest distance from it are used.",
      "exit status: 0 all grasps force closure, 1 some are not, 2 bad input or usage\n");
  t.Group("options");
  t.Positional("FILE.json", "the plan file", [&a](const std::string& f) {
    if (!a.file.empty()) {
      throw UsageError("more than one input file: '" + a.file + "' and '" + f + "'");
    }
    a.file = f;
  });
  t.Value("--mu", "X", "friction coefficient for contacts without edges (default: the file's)",
          [&a](const std::string& v) {
            a.mu_override = cli::ParseNumber<double>("--mu", v);
            Require(*a.mu_override > 0 && *a.mu_override <= FrictionCone::kMaxMu, "--mu",
                    "in (0, 1000]", *a.mu_override);
          });
  t.Value("--edges", "M", "cone edges for contacts without edges (default: the file's)",
          [&a](const std::string& v) {
            a.edges_override = cli::ParseNumber<int>("--edges", v);
            Require(*a.edges_override >= 3 && *a.edges_override <= FrictionCone::kMaxConeEdges,
                    "--edges", "in [3, " + std::to_string(FrictionCone::kMaxConeEdges) + "]",
                    *a.edges_override);
          });
  t.Value("--json", "FILE", "also write the verdicts as JSON ('-' for standard output)",
          [&a](const std::string& v) { a.json_path = v; });
  return t;
}

}  // namespace

std::string CheckUsage() {
  CheckArguments unused;
  return CheckTable(unused).Usage();
}

int RunCheck(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CheckArguments a;
  try {
    if (!CheckTable(a).Parse(args)) {
      out << CheckUsage();
      return 0;
    }
    if (a.file.empty()) throw UsageError("no input file");
    if (!a.json_path.empty()) RequireWritable("--json", a.json_path, true);
  } catch (const UsageError& e) {
    err << "fcgrasp check: " << e.what() << " (see fcgrasp check --help)\n";
    return 2;
  }
  const std::string& file = a.file;
  const std::string& json_path = a.json_path;
  const std::optional<double>& mu_override = a.mu_override;
  const std::optional<int>& edges_override = a.edges_override;

  const auto start = std::chrono::steady_clock::now();
  std::vector<std::vector<Contact>> grasps;
  Eigen::Vector3d reference;
  double scale = 0.0;
  std::string frame_note;
  std::optional<FrictionCone> cone;
  try {
    std::error_code fs_error;
    if (std::filesystem::is_directory(file, fs_error)) {
      throw std::runtime_error("is a directory, not a file");
    }
    std::ifstream in(file, std::ios::binary);
    if (!in) throw std::runtime_error(std::string("cannot open (") + std::strerror(errno) + ")");
    std::ostringstream contents;
    if (in.peek() != std::ifstream::traits_type::eof()) contents << in.rdbuf();
    if (in.bad()) throw std::runtime_error("read error");
    const std::string text = contents.str();
    const json doc = cli::ParseJson(text);
    const json& grasp_values = Array(Member(doc, "grasps", "top level"), "grasps");
    bool needs_cone = false;
    std::vector<Eigen::Vector3d> all_positions;
    for (size_t g = 0; g < grasp_values.size(); ++g) {
      const std::string gw = "grasps[" + std::to_string(g) + "]";
      const json& contact_values = Array(Member(grasp_values[g], "contacts", gw), gw + ".contacts");
      std::vector<Contact> grasp;
      for (size_t c = 0; c < contact_values.size(); ++c) {
        const std::string cw = gw + ".contacts[" + std::to_string(c) + "]";
        Contact contact;
        contact.position = Vector3(Member(contact_values[c], "position", cw), cw + ".position");
        contact.normal = Vector3(Member(contact_values[c], "normal", cw), cw + ".normal");
        const double norm = contact.normal.norm();
        if (!(norm > 1e-12)) throw std::runtime_error(cw + ".normal: zero length");
        // As ObjectModel does: a unit normal (a plan file's) keeps its bits, and its cone edges
        // are those the planner built.
        if (std::abs(norm - 1.0) > kUnitNormTolerance) contact.normal /= norm;
        if (Has(contact_values[c], "edges")) {
          const json& e = Array(contact_values[c].at("edges"), cw + ".edges");
          if (e.empty()) throw std::runtime_error(cw + ".edges: empty");
          contact.edges.resize(3, e.size());
          for (size_t j = 0; j < e.size(); ++j) {
            contact.edges.col(j) = Vector3(e[j], cw + ".edges[" + std::to_string(j) + "]");
          }
        } else {
          needs_cone = true;
        }
        all_positions.push_back(contact.position);
        grasp.push_back(std::move(contact));
      }
      grasps.push_back(std::move(grasp));
    }
    if (needs_cone) {
      double mu = 0.0;
      int m = 3;
      if (mu_override) {
        mu = *mu_override;
      } else if (Has(doc, "mu")) {
        mu = Number(doc.at("mu"), "mu");
      } else {
        throw std::runtime_error("contacts without edges need mu (in the file or --mu)");
      }
      if (edges_override) {
        m = *edges_override;
      } else if (Has(doc, "cone_edges")) {
        // Checked before the conversion: a double outside int's range does not convert.
        const double edges = Number(doc.at("cone_edges"), "cone_edges");
        if (!(edges >= 3 && edges <= FrictionCone::kMaxConeEdges) || edges != std::floor(edges)) {
          throw std::runtime_error("cone_edges: expected an integer in [3, " +
                                   std::to_string(FrictionCone::kMaxConeEdges) + "], got " +
                                   NumberText(edges));
        }
        m = static_cast<int>(edges);
      }
      cone.emplace(mu, m);  // validates mu
    }
    if (Has(doc, "torque_reference") && Has(doc, "torque_scale")) {
      reference = Vector3(doc.at("torque_reference"), "torque_reference");
      scale = Number(doc.at("torque_scale"), "torque_scale");
      if (!(scale > 0.0) || !std::isfinite(scale)) {
        throw std::runtime_error("torque_scale must be finite and > 0, got " + NumberText(scale));
      }
    } else if (!all_positions.empty()) {
      reference.setZero();
      for (const auto& p : all_positions) reference += p;
      reference /= static_cast<double>(all_positions.size());
      for (const auto& p : all_positions) scale = std::max(scale, (p - reference).norm());
      if (!(scale > 0.0)) scale = 1.0;
      frame_note = " (no torque_reference/torque_scale in the file: centroid of the contacts)";
    }
    // The exact hull takes at most kMaxHullWrenches wrenches.
    for (size_t g = 0; g < grasps.size(); ++g) {
      size_t wrenches = 0;
      for (const Contact& c : grasps[g]) wrenches += c.edges.cols() ? c.edges.cols() : cone->edges();
      if (wrenches > static_cast<size_t>(kMaxHullWrenches)) {
        throw std::runtime_error("grasps[" + std::to_string(g) + "]: " + std::to_string(wrenches) +
                                 " wrenches (contacts x edges), more than the " +
                                 std::to_string(kMaxHullWrenches) + " the exact checker takes");
      }
    }
  } catch (const std::exception& e) {
    err << "fcgrasp check: " << file << ": " << e.what() << "\n";
    return 2;
  }

  ExactCheckOptions options;
  options.compute_lp_margin = true;
  const ExactClosureChecker checker(options);
  std::vector<ExactCheckResult> results;
  for (const auto& grasp : grasps) {
    std::vector<Wrench> columns;
    for (const Contact& c : grasp) {
      const Eigen::Matrix3Xd edges = c.edges.cols() ? c.edges : cone->Edges(c.normal);
      for (Eigen::Index j = 0; j < edges.cols(); ++j) {
        columns.push_back(PrimitiveWrench(c.position, edges.col(j), reference, scale));
      }
    }
    WrenchMatrix w(6, columns.size());
    for (size_t j = 0; j < columns.size(); ++j) w.col(j) = columns[j];
    results.push_back(checker.Check(w));
  }
  const double check_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  int closing = 0;
  for (const auto& r : results) closing += r.force_closure;
  std::ostream& summary = json_path == "-" ? err : out;
  summary << "fcgrasp check: " << file << ", " << results.size() << " grasps, torque reference "
          << Vector3Text(reference) << ", torque scale " << scale << frame_note << "\n";
  for (size_t g = 0; g < results.size(); ++g) {
    const ExactCheckResult& r = results[g];
    summary << "  grasp " << g + 1 << ": "
            << (r.force_closure ? "force closure" : "NOT force closure") << " (exact), epsilon "
            << std::setprecision(6) << r.epsilon << ", LP margin " << r.lp_margin << ", rank "
            << r.rank;
    if (!r.degeneracy.empty()) summary << " (" << r.degeneracy << ")";
    summary << "\n";
  }
  summary << closing << " of " << results.size() << " grasps are force closure\n";

  if (!json_path.empty()) {
    ordered_json j;
    j["input"] = file;
    j["torque_reference"] = Vector3Json(reference);
    j["torque_scale"] = scale;
    ordered_json verdicts = ordered_json::array();
    for (const ExactCheckResult& r : results) {
      verdicts.push_back({{"force_closure", r.force_closure},
                          {"epsilon", r.epsilon},
                          {"lp_margin", r.lp_margin},
                          {"rank", r.rank},
                          {"degeneracy", r.degeneracy}});
    }
    j["grasps"] = std::move(verdicts);
    j["timing_ms"] = {{"check", check_ms}};
    // The document and "grasps" one member per line; each grasp on one line.
    const std::string text = cli::DumpJson(j, 2);
    if (json_path == "-") {
      out << text;
    } else if (const std::string problem = WriteFile(json_path, text); !problem.empty()) {
      err << "fcgrasp check: --json: " << problem << "\n";
      return 2;
    }
  }
  return closing == static_cast<int>(results.size()) ? 0 : 1;
}

}  // namespace fcgrasp::apps
