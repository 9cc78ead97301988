#include "tests/walk_world.h"

#include <stdexcept>
#include <utility>
#include <vector>

#include "core/procedural_structures.h"
#include "core/roadmap_builder.h"

namespace coverwalk::test {

const WalkWorld& TheWalkWorld() {
  static const WalkWorld* world = [] {
    auto* w = new WalkWorld;
    std::vector<ScenePart> parts(1);
    parts[0].name = "sphere";
    UvSphereOptions sphere;
    sphere.radius = 3.0;
    sphere.segments = 12;
    sphere.rings = 8;
    parts[0].mesh = MakeUvSphere(sphere);
    StructureOptions structure;
    structure.spacing = 0.0;
    w->problem = std::make_unique<InspectionProblem>(
        std::move(parts), structure, SonarOptions(), VehicleOptions());
    RoadmapOptions options;
    options.seed = 3;
    options.threads = 1;
    options.progress = false;
    const Configuration q0{Vec3(0, 0, 6), -kPi / 2};
    RoadmapResult r =
        RoadmapBuilder(options, w->problem->sonar(), w->problem->validator())
            .Build(q0);
    if (r.status != RoadmapResult::Status::kComplete) {
      throw std::runtime_error("the walk world's roadmap is incomplete:\n" +
                               r.FullReport());
    }
    w->graph = std::move(r.graph);
    return w;
  }();
  return *world;
}

}  // namespace coverwalk::test
