// Everything the planner needs about one inspection task, built once and
// owned together: the scene (parts, rays, collisions), the structure nodes,
// their spatial index, the sonar model, the C-space box and the motion
// validator. Immovable: the members refer to each other.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "core/motion_validator.h"
#include "core/node_index.h"
#include "core/scene.h"
#include "core/sonar_model.h"
#include "core/structure.h"

namespace coverwalk {

// The sonar pitch of a start that does not give one [rad]: straight down
// (-pi/2), clamped to the box's pitch range. The automatic start and a
// config's start without pitch_deg both use it, so that a start that only
// fixes the position plans the same walk as the automatic one there.
double DefaultStartPitch(const CspaceBox& box);

class InspectionProblem {
 public:
  // `cspace` defaults to the scene's bounding box grown by the sonar's
  // maximum range, with the full pitch range [-90 deg, 90 deg]. Throws
  // InputError for invalid options or an empty/uninspected scene.
  InspectionProblem(std::vector<ScenePart> parts,
                    const StructureOptions& structure,
                    const SonarOptions& sonar, const VehicleOptions& vehicle,
                    std::optional<CspaceBox> cspace = std::nullopt);
  // The same with the structure nodes already built on the scene's mesh.
  InspectionProblem(std::unique_ptr<Scene> scene, Structure structure,
                    const SonarOptions& sonar, const VehicleOptions& vehicle,
                    std::optional<CspaceBox> cspace = std::nullopt);
  InspectionProblem(const InspectionProblem&) = delete;
  InspectionProblem& operator=(const InspectionProblem&) = delete;

  const Scene& scene() const { return *scene_; }
  const Structure& structure() const { return structure_; }
  const NodeIndex& index() const { return *index_; }
  const SonarModel& sonar() const { return *sonar_; }
  const CspaceBox& cspace() const { return validator_->cspace(); }
  const MotionValidator& validator() const { return *validator_; }

  // A collision-free start configuration inside the box, for configs that
  // give none: the first free one of (1) points above the centre of the
  // scene's top face, 0.5 m apart upward from one vehicle radius, pitch
  // DefaultStartPitch(box); (2) the first 10000 Sobol samples of the box
  // (seed 0). Throws InputError when none is free.
  Configuration DefaultStart() const;

  // The default box: scene bounds grown by `margin` [m], pitch +-90 deg.
  static CspaceBox DefaultCspace(const Scene& scene, double margin);

 private:
  std::unique_ptr<Scene> scene_;
  Structure structure_;
  std::unique_ptr<NodeIndex> index_;
  std::unique_ptr<SonarModel> sonar_;
  std::unique_ptr<MotionValidator> validator_;
};

}  // namespace coverwalk
