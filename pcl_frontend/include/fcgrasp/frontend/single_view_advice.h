#pragma once

// What to tell a user whose single view gave no grasp. Header-only: the tool reads it without
// linking the front end (its point-cloud stages are a plugin, loaded on demand).

#include <string>

#include "fcgrasp/frontend/cloud_pipeline.h"

namespace fcgrasp::frontend {

/// How a front end spells its options, for the advice below: the tool's "--remove-plane", the
/// nodelet's "~remove_plane".
struct OptionNames {
  /// The option that removes the table under the object.
  std::string remove_plane = "--remove-plane";
  /// The option that gives the up direction, with its value's form.
  std::string up = "--up X,Y,Z";
  /// The option that chooses the completion (its value "none" turns completion off).
  std::string complete = "--complete";
  /// How to give several views of the object, as the end of a sentence.
  std::string merge = "merge registered views from around it (fcgrasp plan view1.pcd view2.pcd ...)";
};

/// One sentence for a single view whose contacts cannot close a grasp: after a completion, that
/// the points which could close it were excluded (the caller's counts say by what), without
/// suggesting the completion again; without one, the option that is missing (a support, or
/// completion turned off) or why no shape explained the view. Empty for a complete object.
inline std::string SingleViewAdvice(const PipelineReport& r, const OptionNames& names = {}) {
  if (!r.single_view) return "";
  if (r.completion != "none") {
    return "The view was completed (" + r.completion + ", " + std::to_string(r.predicted_points) +
           " predicted points), but the points that could close a grasp on the completed shape "
           "are not contacts (the counts above say why): " + names.merge + ", or plan on a mesh.";
  }
  if (r.completion_reason.rfind("not completed: ", 0) == 0) {
    return "The cloud is a single view, and " + r.completion_reason.substr(15) + ": " +
           names.merge + ", or plan on a mesh.";
  }
  if (r.completion_reason == "completion off") {
    return "The cloud is a single view of the object: complete its unseen side (drop " +
           names.complete + " none), " + names.merge + ", or plan on a mesh.";
  }
  return "The cloud is a single view of the object with no support to complete it from: remove "
         "the table under it (" + names.remove_plane + ") or give the up direction (" + names.up +
         "), " + names.merge + ", or plan on a mesh.";
}

}  // namespace fcgrasp::frontend
