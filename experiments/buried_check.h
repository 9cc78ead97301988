// The buried-node classification (core/buried_nodes.h) checked against the
// planner on one experiment: the roadmap is grown as before
// (structure.exclude_buried=false: every node a target, the missing-view
// search run for each unobserved one), and a node it observes must never be
// classified buried; then, optionally, grown again with the buried nodes
// left out, to measure what that saves. Used by experiments/bench/
// check_buried (every config and shared mesh) and its test.
#pragma once

#include <cstdint>
#include <vector>

#include "experiments/experiment_config.h"

namespace coverwalk {

struct BuriedCheck {
  int32_t nodes = 0;     // structure nodes
  int32_t candidates = 0;  // BuriedNodes::candidates
  int32_t buried = 0;    // classified buried
  // Classified buried, yet observed by the roadmap that has every node as a
  // target: must be empty.
  std::vector<int32_t> observed_buried;
  int32_t unobservable = 0;         // that roadmap's unobservable nodes
  int32_t buried_unobservable = 0;  // of which classified buried
  double classify_seconds = 0.0;
  double old_seconds = 0.0;   // roadmap with every node a target
  double new_seconds = -1.0;  // roadmap without the buried ones (-1: not run)
  int64_t old_view_searches = 0;
  int64_t new_view_searches = -1;
};

// `config`'s planner settings are used as they are (seed, threads,
// progress). Throws InputError as plan does.
BuriedCheck CheckBuriedAgainstRoadmap(const ExperimentConfig& config,
                                      bool rebuild);

}  // namespace coverwalk
