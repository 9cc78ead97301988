#include "core/scene.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/procedural_structures.h"
#include "core/triangle_mesh.h"

namespace coverwalk {
namespace {

// Closed axis-aligned cube [lo, lo + side]^3 (MakeBox: 12 triangles
// wound outwards, faces split from their lowest corner).
TriangleMesh Cube(const Vec3& lo, double side) {
  return MakeBox(Aabb(lo, lo + Vec3::Constant(side)));
}

// Square plate x = `x`, |y|, |z| <= size / 2 around (x, cy, cz).
TriangleMesh PlateX(double x, double cy, double cz, double size) {
  const double h = 0.5 * size;
  TriangleMesh mesh;
  mesh.vertices = {Vec3(x, cy - h, cz - h), Vec3(x, cy + h, cz - h),
                   Vec3(x, cy + h, cz + h), Vec3(x, cy - h, cz + h)};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

ScenePart Part(std::string name, PartRole role, TriangleMesh mesh) {
  ScenePart part;
  part.name = std::move(name);
  part.role = role;
  part.mesh = std::move(mesh);
  return part;
}

// An inspected unit cube at the origin, an obstacle plate at x = 3 between it
// and viewers further along +x, and a second inspected cube at y = 5.
std::vector<ScenePart> ThreeParts() {
  std::vector<ScenePart> parts;
  parts.push_back(Part("cube", PartRole::kInspect, Cube(Vec3(0, 0, 0), 1.0)));
  parts.push_back(
      Part("screen", PartRole::kObstacle, PlateX(3.0, 0.5, 0.5, 2.0)));
  parts.push_back(Part("cube2", PartRole::kInspect, Cube(Vec3(0, 5, 0), 1.0)));
  return parts;
}

TEST(Scene, PartRoleNames) {
  EXPECT_STREQ(PartRoleName(PartRole::kInspect), "inspect");
  EXPECT_STREQ(PartRoleName(PartRole::kObstacle), "obstacle");
}

TEST(Scene, MergesPartsAndTagsEveryTriangleWithItsPartAndRole) {
  const std::vector<ScenePart> original = ThreeParts();
  const Scene scene(ThreeParts());
  ASSERT_EQ(scene.parts().size(), 3u);
  EXPECT_EQ(scene.parts()[1].name, "screen");
  EXPECT_EQ(scene.mesh().num_triangles(), 12 + 2 + 12);
  EXPECT_EQ(scene.mesh().num_vertices(), 8 + 4 + 8);
  ASSERT_EQ(scene.triangle_part().size(), 26u);
  ASSERT_EQ(scene.inspect_mask().size(), 26u);
  int32_t inspected = 0;
  for (uint8_t m : scene.inspect_mask()) inspected += m;
  EXPECT_EQ(scene.num_inspected_triangles(), inspected);
  EXPECT_GT(inspected, 0);

  int32_t merged = 0;
  for (size_t p = 0; p < original.size(); ++p) {
    const TriangleMesh& mesh = original[p].mesh;
    for (int32_t t = 0; t < mesh.num_triangles(); ++t, ++merged) {
      EXPECT_EQ(scene.triangle_part()[merged], static_cast<int32_t>(p));
      EXPECT_EQ(scene.inspect_mask()[merged],
                original[p].role == PartRole::kInspect ? 1 : 0);
      for (int corner = 0; corner < 3; ++corner) {
        EXPECT_EQ(scene.mesh().Corner(merged, corner), mesh.Corner(t, corner));
      }
    }
  }
  const Aabb bounds = scene.Bounds();
  EXPECT_EQ(bounds.min, Vec3(0, -0.5, -0.5));
  EXPECT_EQ(bounds.max, Vec3(3, 6, 1.5));
}

TEST(Scene, ObstaclePartBlocksSightLinesAndTheVehicle) {
  const Scene scene(ThreeParts());
  const Vec3 node(1.0, 0.5, 0.5);  // on the +x face of the inspected cube
  EXPECT_TRUE(scene.rays().Occluded(Vec3(6, 0.5, 0.5), node));  // screen
  EXPECT_FALSE(scene.rays().Occluded(Vec3(2.5, 0.5, 0.5), node));
  EXPECT_TRUE(scene.rays().Occluded(Vec3(-3, 0.5, 0.5), node));  // own shell
  // The vehicle may not pass through the screen either.
  EXPECT_TRUE(scene.collisions().CapsuleCollides(Vec3(2, 0.5, 0.5),
                                                 Vec3(4.5, 0.5, 0.5), 0.3));
  EXPECT_FALSE(scene.collisions().SphereCollides(Vec3(2, 0.5, 0.5), 0.3));
  EXPECT_NEAR(scene.collisions().Clearance(Vec3(2, 0.5, 0.5), 10.0), 1.0,
              1e-12);
}

TEST(Scene, ThrowsInputErrorWithoutTriangles) {
  EXPECT_THROW(Scene(std::vector<ScenePart>{}), InputError);
  std::vector<ScenePart> empty_parts;
  empty_parts.push_back(Part("a", PartRole::kInspect, TriangleMesh()));
  empty_parts.push_back(Part("b", PartRole::kObstacle, TriangleMesh()));
  EXPECT_THROW(Scene(std::move(empty_parts)), InputError);
}

TEST(Scene, ThrowsInputErrorWithoutInspectedTriangles) {
  std::vector<ScenePart> parts;
  parts.push_back(Part("hull", PartRole::kObstacle, Cube(Vec3(0, 0, 0), 1.0)));
  parts.push_back(Part("empty", PartRole::kInspect, TriangleMesh()));
  try {
    Scene scene(std::move(parts));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'hull' (obstacle, 12 triangles)"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("inspect"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace coverwalk
