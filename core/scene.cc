#include "core/scene.h"

#include <string>
#include <utility>

#include "core/errors.h"

namespace coverwalk {

const char* PartRoleName(PartRole role) {
  switch (role) {
    case PartRole::kInspect:
      return "inspect";
    case PartRole::kObstacle:
      return "obstacle";
  }
  return "unknown";
}

Scene::Scene(std::vector<ScenePart> parts) : parts_(std::move(parts)) {
  int64_t inspected = 0;
  for (size_t i = 0; i < parts_.size(); ++i) {
    const ScenePart& part = parts_[i];
    mesh_.Append(part.mesh);
    triangle_part_.insert(triangle_part_.end(), part.mesh.triangles.size(),
                          static_cast<int32_t>(i));
    const uint8_t inspect = part.role == PartRole::kInspect ? 1 : 0;
    inspect_mask_.insert(inspect_mask_.end(), part.mesh.triangles.size(),
                         inspect);
    if (inspect) inspected += part.mesh.num_triangles();
  }
  num_inspected_ = static_cast<int32_t>(inspected);
  if (mesh_.empty()) {
    throw InputError("Scene: the " + std::to_string(parts_.size()) +
                     " part(s) hold no triangle; expected at least one part "
                     "with role 'inspect' and triangles");
  }
  if (inspected == 0) {
    std::string names;
    for (const ScenePart& part : parts_) {
      if (!names.empty()) names += ", ";
      names += "'" + part.name + "' (" + PartRoleName(part.role) + ", " +
               std::to_string(part.mesh.num_triangles()) + " triangles)";
    }
    throw InputError("Scene: no triangle to inspect among the parts " + names +
                     "; expected at least one part with role 'inspect' and "
                     "triangles");
  }
  rays_ = std::make_unique<RayCaster>(mesh_);
  collisions_ = std::make_unique<CollisionChecker>(mesh_);
}

}  // namespace coverwalk
