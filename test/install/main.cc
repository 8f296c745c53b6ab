#include <fcgrasp/builtin_objects.h>
#include <fcgrasp/synthesis.h>

#include <iostream>

int main() {
  const fcgrasp::ObjectModel sphere = fcgrasp::MakeSphere();
  fcgrasp::SynthesisOptions options;
  options.grasps = 2;
  const fcgrasp::SynthesisResult result = fcgrasp::PlanGrasps(sphere, options);
  std::cout << "consumer: " << result.grasps.size() << " grasps on " << sphere.size()
            << " points\n";
  return result.grasps.size() == 2 ? 0 : 1;
}
