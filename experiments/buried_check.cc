#include "experiments/buried_check.h"

#include <memory>
#include <utility>

#include "core/buried_nodes.h"
#include "core/inspection_problem.h"
#include "core/roadmap_builder.h"
#include "experiments/scene_builder.h"

namespace coverwalk {

BuriedCheck CheckBuriedAgainstRoadmap(const ExperimentConfig& config,
                                      bool rebuild) {
  BuiltScene built = BuildScene(config);
  const std::unique_ptr<InspectionProblem> problem =
      MakeInspectionProblem(config, std::move(built));
  const Configuration q0 = StartConfiguration(config, *problem);
  BuriedNodeOptions options = config.buried;
  options.exclude = true;
  const BuriedNodes buried =
      ClassifyBuriedNodes(*problem, options, config.planner.threads);
  const RoadmapBuilder builder(config.planner, problem->sonar(),
                               problem->validator());
  const RoadmapResult old_roadmap = builder.Build(q0);

  BuriedCheck check;
  check.nodes = problem->structure().size();
  check.candidates = buried.candidates;
  check.buried = buried.count;
  check.classify_seconds = buried.seconds;
  check.old_seconds = old_roadmap.seconds;
  check.old_view_searches = old_roadmap.view_searches;
  check.unobservable =
      static_cast<int32_t>(old_roadmap.graph.unobservable.size());
  std::vector<uint8_t> unobservable(buried.buried.size(), 0);
  for (const UnobservableNode& u : old_roadmap.graph.unobservable) {
    unobservable[static_cast<size_t>(u.node)] = 1;
  }
  for (int32_t k = 0; k < check.nodes; ++k) {
    if (!buried.buried[static_cast<size_t>(k)]) continue;
    if (unobservable[static_cast<size_t>(k)]) {
      ++check.buried_unobservable;
    } else {
      check.observed_buried.push_back(k);
    }
  }
  if (rebuild) {
    const RoadmapResult new_roadmap = builder.Build(q0, &buried);
    check.new_seconds = new_roadmap.seconds + buried.seconds;
    check.new_view_searches = new_roadmap.view_searches;
  }
  return check;
}

}  // namespace coverwalk
