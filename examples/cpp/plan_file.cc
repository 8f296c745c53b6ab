// Plans 4-finger force-closure grasps on a mesh or a point cloud as `fcgrasp plan FILE` does,
// then proves each with the exact checker:
//   plan_file FILE [GRASPS]
// Exit status 0 when every grasp asked for was found and proven, 1 when fewer were found, 2 on
// bad input (the message names the file and the problem), 3 if a grasp failed the exact check
// (never: the planner's grasps are force closure).
#include <fcgrasp/exact_checker.h>
#include <fcgrasp/frontend/cloud_pipeline.h>
#include <fcgrasp/frontend/surface.h>
#include <fcgrasp/synthesis.h>

#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  namespace fe = fcgrasp::frontend;
  if (argc < 2 || argc > 3) {
    std::cerr << "usage: plan_file FILE [GRASPS]\n";
    return 2;
  }
  try {
    // The front end with the tool's defaults: normals from the file, its faces or estimated,
    // oriented outward, each with its error bound; downsampled to about 3,000 points.
    const fe::Surface surface = fe::LoadSurface(argv[1]);
    const fe::PreparedObject prepared = fe::PrepareObject(surface, fe::PipelineOptions{});

    // The planner's object, in the tool's torque frame and with the normals' uncertainty, so
    // that each contact's cone is narrowed by its own normal's bound.
    fcgrasp::ObjectModelOptions model;
    model.torque_reference = prepared.torque_reference;
    model.torque_scale = prepared.torque_scale;
    model.observed = prepared.observed;
    const fcgrasp::ObjectModel object(prepared.points, prepared.normals, model,
                                      prepared.uncertainty);

    fcgrasp::SynthesisOptions options;  // 4 fingers, mu 0.5, 3 cone edges, seed 1
    options.grasps = 5;
    if (argc == 3) {
      char* end = nullptr;
      const long grasps = std::strtol(argv[2], &end, 10);
      if (end == argv[2] || *end != '\0' || grasps < 1 || grasps > 100000) {
        std::cerr << "plan_file: GRASPS must be an integer in [1, 100000], got '" << argv[2]
                  << "'\n";
        return 2;
      }
      options.grasps = static_cast<int>(grasps);
    }
    const fcgrasp::SynthesisResult result = fcgrasp::PlanGrasps(object, options);
    std::cout << argv[1] << ": " << object.size() << " points, " << result.grasps.size()
              << " of " << options.grasps << " grasps ("
              << fcgrasp::Describe(result.stop_reason, options) << ")\n";

    // Each grasp proven force closure in exact arithmetic, with its Ferrari-Canny epsilon.
    const fcgrasp::ExactClosureChecker checker;
    for (size_t g = 0; g < result.grasps.size(); ++g) {
      const fcgrasp::Grasp& grasp = result.grasps[g];
      const fcgrasp::ExactCheckResult exact =
          checker.Check(fcgrasp::GraspWrenches(object, grasp));
      std::cout << "  grasp " << g + 1 << ": contacts";
      for (int c : grasp.contacts) std::cout << ' ' << c;
      std::cout << "  quality " << grasp.basis_quality << "  exact: "
                << (exact.force_closure ? "force closure" : "NOT force closure")
                << ", epsilon " << exact.epsilon << '\n';
      if (!exact.force_closure) return 3;  // never: the planner's grasps are force closure
    }
    return static_cast<int>(result.grasps.size()) == options.grasps ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "plan_file: " << e.what() << '\n';
    return 2;
  }
}
