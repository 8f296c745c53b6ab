#include <fcgrasp/builtin_objects.h>
#include <fcgrasp/frontend/cloud_pipeline.h>
#include <fcgrasp/synthesis.h>

#include <iostream>

int main() {
  const fcgrasp::ObjectModel sphere = fcgrasp::MakeSphere();
  fcgrasp::SynthesisOptions options;
  options.grasps = 2;
  const fcgrasp::SynthesisResult result = fcgrasp::PlanGrasps(sphere, options);
  // The front end (fcgrasp::pcl): the sphere's points without their normals, estimated again.
  fcgrasp::frontend::Surface bare;
  bare.points = sphere.points();
  const fcgrasp::frontend::PreparedObject prepared =
      fcgrasp::frontend::PrepareObject(bare, fcgrasp::frontend::PipelineOptions{});
  std::cout << "consumer: " << result.grasps.size() << " grasps on " << sphere.size()
            << " points; front end: " << prepared.points.cols() << " points with normals\n";
  return result.grasps.size() == 2 && prepared.points.cols() == sphere.size() ? 0 : 1;
}
