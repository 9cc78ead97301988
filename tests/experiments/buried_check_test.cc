// The buried-node classification never buries a node the planner observes:
// checked on every bundled config, which between them load every mesh of
// ../shared/meshes (the propeller, the DTC stern, the Aurora ship, the twin
// nozzle stern as its copy in tests/data) and the procedural structures.
#include "experiments/buried_check.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "experiments/experiment_config.h"

namespace coverwalk {
namespace {

class BuriedCheckOnConfig : public ::testing::TestWithParam<const char*> {};

TEST_P(BuriedCheckOnConfig, NoNodeTheRoadmapObservesIsClassifiedBuried) {
  const std::string path =
      std::string(COVERWALK_SOURCE_DIR) + "/configs/" + GetParam() + ".yaml";
  ExperimentConfig config = LoadExperimentConfig(path);
  config.planner.progress = false;
  const BuriedCheck c = CheckBuriedAgainstRoadmap(config, /*rebuild=*/false);
  EXPECT_GT(c.nodes, 0);
  EXPECT_TRUE(c.observed_buried.empty())
      << c.observed_buried.size() << " buried nodes observed, the first "
      << c.observed_buried.front();
  EXPECT_EQ(c.buried_unobservable, c.buried);
  EXPECT_LE(c.buried, c.candidates);
  EXPECT_LE(c.buried_unobservable, c.unobservable);
}

INSTANTIATE_TEST_SUITE_P(EveryConfig, BuriedCheckOnConfig,
                         ::testing::Values("sphere", "cubes", "tubes",
                                           "propeller", "ship_stern",
                                           "stern_section", "ship_aurora",
                                           "dtc_stern"));

TEST(BuriedCheck, TheConfigListAboveIsEveryBundledConfig) {
  int configs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(
           std::string(COVERWALK_SOURCE_DIR) + "/configs")) {
    if (entry.path().extension() == ".yaml") ++configs;
  }
  EXPECT_EQ(configs, 8);
}

}  // namespace
}  // namespace coverwalk
