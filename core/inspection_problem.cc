#include "core/inspection_problem.h"

#include <algorithm>

#include "core/cspace_sampler.h"
#include "core/errors.h"

namespace coverwalk {
namespace {

std::vector<Vec3> NodePositions(const Structure& structure) {
  std::vector<Vec3> points;
  points.reserve(structure.nodes.size());
  for (const StructureNode& node : structure.nodes) points.push_back(node.position);
  return points;
}

}  // namespace

double DefaultStartPitch(const CspaceBox& box) {
  return std::clamp(-kPi / 2.0, box.min_pitch, box.max_pitch);
}

Configuration InspectionProblem::DefaultStart() const {
  const CspaceBox& box = cspace();
  const Aabb bounds = scene_->Bounds();
  Configuration q;
  q.pitch = DefaultStartPitch(box);
  const double radius = validator_->vehicle().radius;
  for (int k = 0; k <= 40; ++k) {
    q.position = Vec3(bounds.Center().x(), bounds.Center().y(),
                      bounds.max.z() + radius + 0.5 * k);
    if (validator_->IsFree(q)) return q;
  }
  CspaceSampler sampler(box, 0);
  for (int i = 0; i < 10000; ++i) {
    q = sampler.Next();
    if (validator_->IsFree(q)) return q;
  }
  throw InputError(
      "no collision-free start configuration found in the C-space box; give "
      "one under start: {position: [x, y, z], pitch_deg: p}");
}

CspaceBox InspectionProblem::DefaultCspace(const Scene& scene, double margin) {
  CspaceBox box;
  box.box = scene.Bounds().Grown(margin);
  return box;
}

InspectionProblem::InspectionProblem(std::vector<ScenePart> parts,
                                     const StructureOptions& structure,
                                     const SonarOptions& sonar,
                                     const VehicleOptions& vehicle,
                                     std::optional<CspaceBox> cspace)
    : scene_(std::make_unique<Scene>(std::move(parts))) {
  structure_ = BuildStructure(scene_->mesh(), scene_->inspect_mask(), structure);
  index_ = std::make_unique<NodeIndex>(NodePositions(structure_));
  sonar_ = std::make_unique<SonarModel>(sonar, structure_, *index_, scene_->rays());
  validator_ = std::make_unique<MotionValidator>(
      scene_->collisions(),
      cspace ? *cspace : DefaultCspace(*scene_, sonar.max_range), vehicle);
}

InspectionProblem::InspectionProblem(std::unique_ptr<Scene> scene,
                                     Structure structure,
                                     const SonarOptions& sonar,
                                     const VehicleOptions& vehicle,
                                     std::optional<CspaceBox> cspace)
    : scene_(std::move(scene)), structure_(std::move(structure)) {
  index_ = std::make_unique<NodeIndex>(NodePositions(structure_));
  sonar_ = std::make_unique<SonarModel>(sonar, structure_, *index_, scene_->rays());
  validator_ = std::make_unique<MotionValidator>(
      scene_->collisions(),
      cspace ? *cspace : DefaultCspace(*scene_, sonar.max_range), vehicle);
}

}  // namespace coverwalk
