// The scene: every part's triangles merged into one mesh, each triangle
// tagged with its part and role, with the line-of-sight and collision BVHs
// built over all of them.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/collision_checker.h"
#include "core/ray_caster.h"
#include "core/triangle_mesh.h"

namespace coverwalk {

enum class PartRole {
  kInspect,   // carries structure nodes; blocks rays and the vehicle
  kObstacle,  // blocks rays and the vehicle only (e.g. a hull around a propeller)
};
const char* PartRoleName(PartRole role);

struct ScenePart {
  std::string name;
  PartRole role = PartRole::kInspect;
  TriangleMesh mesh;  // metres
};

class Scene {
 public:
  // Throws InputError when there is no triangle at all or no inspected one.
  explicit Scene(std::vector<ScenePart> parts);

  const std::vector<ScenePart>& parts() const { return parts_; }
  const TriangleMesh& mesh() const { return mesh_; }  // all parts merged
  // Part index of each merged triangle.
  const std::vector<int32_t>& triangle_part() const { return triangle_part_; }
  // 1 where the merged triangle belongs to an inspected part.
  const std::vector<uint8_t>& inspect_mask() const { return inspect_mask_; }
  // Merged triangles that belong to inspected parts.
  int32_t num_inspected_triangles() const { return num_inspected_; }
  Aabb Bounds() const { return mesh_.Bounds(); }

  const RayCaster& rays() const { return *rays_; }
  const CollisionChecker& collisions() const { return *collisions_; }

 private:
  std::vector<ScenePart> parts_;
  TriangleMesh mesh_;
  std::vector<int32_t> triangle_part_;
  std::vector<uint8_t> inspect_mask_;
  int32_t num_inspected_ = 0;
  std::unique_ptr<RayCaster> rays_;
  std::unique_ptr<CollisionChecker> collisions_;
};

}  // namespace coverwalk
