#include "core/collision_checker.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/check.h"
#include "core/errors.h"

namespace coverwalk {
namespace {

using MeshModel = fcl::BVHModel<fcl::OBBRSSd>;

// libccd's GJK for the capsule; sphere-triangle tests and distances are FCL's
// closed forms with either solver. Against analytic answers libccd's capsule
// test is exact down to 1e-7 m and misses penetrations of 1e-8 m; FCL's own
// GJK (GST_INDEP) errs the other way, reporting collisions 1e-7 m early, and
// is 2.7 times slower on capsules (third_party_notes/fcl.md). Both are far
// inside the margin the vehicle radius carries.
constexpr fcl::GJKSolverType kSolver = fcl::GST_LIBCCD;

// Points nearer than this to a triangle have clearance 0 [m]. FCL's
// sphere-triangle distance leaves its output unset when the sphere touches
// the triangle, so Clearance first asks whether a sphere of this radius
// collides and only then runs the distance query on a point (a sphere of
// radius 0), whose every triangle is then strictly farther than 0.
constexpr double kContactRadius = 1e-9;

// Below this length a capsule is replaced by the sphere around it [m].
constexpr double kMinCapsuleLength = 1e-12;

const char* BvhErrorName(int code) {
  switch (code) {
    case fcl::BVH_OK:
      return "BVH_OK";
    case fcl::BVH_ERR_MODEL_OUT_OF_MEMORY:
      return "BVH_ERR_MODEL_OUT_OF_MEMORY";
    case fcl::BVH_ERR_BUILD_OUT_OF_SEQUENCE:
      return "BVH_ERR_BUILD_OUT_OF_SEQUENCE";
    case fcl::BVH_ERR_BUILD_EMPTY_MODEL:
      return "BVH_ERR_BUILD_EMPTY_MODEL";
    case fcl::BVH_ERR_BUILD_EMPTY_PREVIOUS_FRAME:
      return "BVH_ERR_BUILD_EMPTY_PREVIOUS_FRAME";
    case fcl::BVH_ERR_UNSUPPORTED_FUNCTION:
      return "BVH_ERR_UNSUPPORTED_FUNCTION";
    case fcl::BVH_ERR_UNUPDATED_MODEL:
      return "BVH_ERR_UNUPDATED_MODEL";
    case fcl::BVH_ERR_INCORRECT_DATA:
      return "BVH_ERR_INCORRECT_DATA";
    case fcl::BVH_ERR_UNKNOWN:
      return "BVH_ERR_UNKNOWN";
  }
  return "unknown BVHReturnCode";
}

void CheckBvh(int code, const char* call) {
  if (code != fcl::BVH_OK) {
    throw std::runtime_error(std::string("FCL: ") + call + " failed with " +
                             BvhErrorName(code));
  }
}

void CheckRadius(double radius, const char* where) {
  CW_CHECK(std::isfinite(radius) && radius >= 0.0, where);
}

}  // namespace

struct CollisionChecker::Impl {
  // Null for an empty mesh. Shared read-only by all queries: FCL's
  // mesh-vs-primitive queries on an OBBRSS model take it by const pointer
  // and keep their traversal state on the stack. (A fcl::CollisionObject is
  // avoided on purpose: its constructor writes the geometry's local AABB.)
  std::shared_ptr<const MeshModel> model;

  // True when `shape` placed at `pose` touches a triangle.
  bool Collides(const fcl::CollisionGeometryd& shape,
                const fcl::Transform3d& pose) const {
    fcl::CollisionRequestd request;  // one contact, no contact data
    request.num_max_contacts = 1;
    request.enable_contact = false;
    request.gjk_solver_type = kSolver;
    fcl::CollisionResultd result;
    const std::size_t contacts =
        fcl::collide(model.get(), fcl::Transform3d::Identity(), &shape, pose,
                     request, result);
    CW_CHECK(contacts == result.numContacts(),
             "fcl::collide returned an inconsistent contact count");
    return result.isCollision();
  }

  bool SphereCollides(const Vec3& center, double radius) const {
    fcl::Transform3d pose = fcl::Transform3d::Identity();
    pose.translation() = center;
    const fcl::Sphered sphere(radius);
    return Collides(sphere, pose);
  }
};

CollisionChecker::CollisionChecker(const TriangleMesh& mesh)
    : impl_(std::make_unique<Impl>()) {
  if (mesh.empty()) return;  // Nothing to touch.

  const int32_t nv = mesh.num_vertices();
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (int32_t t = 0; t < mesh.num_triangles(); ++t) {
    for (int corner = 0; corner < 3; ++corner) {
      const int32_t v = mesh.triangles[t][corner];
      if (v < 0 || v >= nv) {
        throw InputError("CollisionChecker: triangle " + std::to_string(t) +
                         " has vertex index " + std::to_string(v) +
                         ", expected one in [0, " + std::to_string(nv) + ")");
      }
      if (!mesh.vertices[v].allFinite()) {
        throw InputError("CollisionChecker: vertex " + std::to_string(v) +
                         " of triangle " + std::to_string(t) +
                         " is not finite; expected finite coordinates [m]");
      }
    }
    const Triangle& tri = mesh.triangles[t];
    triangles.emplace_back(static_cast<std::size_t>(tri[0]),
                           static_cast<std::size_t>(tri[1]),
                           static_cast<std::size_t>(tri[2]));
  }
  // A vertex no triangle uses may be non-finite; it would poison the model's
  // bounds (computeLocalAABB runs over all vertices), so stand a used one in.
  std::vector<fcl::Vector3d> vertices(mesh.vertices.begin(),
                                      mesh.vertices.end());
  const Vec3& used = mesh.Corner(0, 0);
  for (fcl::Vector3d& v : vertices) {
    if (!v.allFinite()) v = used;
  }

  auto model = std::make_shared<MeshModel>();
  CheckBvh(model->beginModel(mesh.num_triangles(), nv), "BVHModel::beginModel");
  CheckBvh(model->addSubModel(vertices, triangles), "BVHModel::addSubModel");
  CheckBvh(model->endModel(), "BVHModel::endModel");
  // Precomputed here, single-threaded, so that no query ever writes it.
  model->computeLocalAABB();
  impl_->model = std::move(model);
}

CollisionChecker::~CollisionChecker() = default;

bool CollisionChecker::SphereCollides(const Vec3& center, double radius) const {
  CheckRadius(radius, "SphereCollides: radius must be finite and >= 0");
  if (!center.allFinite()) return true;
  if (impl_->model == nullptr) return false;
  return impl_->SphereCollides(center, radius);
}

bool CollisionChecker::CapsuleCollides(const Vec3& a, const Vec3& b,
                                       double radius) const {
  CheckRadius(radius, "CapsuleCollides: radius must be finite and >= 0");
  if (!a.allFinite() || !b.allFinite()) return true;
  if (impl_->model == nullptr) return false;
  const Vec3 axis = b - a;
  const double length = axis.norm();
  if (length < kMinCapsuleLength) {
    // The sphere around the midpoint contains the (tiny) capsule.
    return impl_->SphereCollides(0.5 * (a + b), radius + 0.5 * length);
  }
  // FCL's capsule: axis along local z, centred at the origin, lz = length.
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  pose.linear() =
      Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), axis / length)
          .toRotationMatrix();
  pose.translation() = 0.5 * (a + b);
  const fcl::Capsuled capsule(radius, length);
  return impl_->Collides(capsule, pose);
}

double CollisionChecker::Clearance(const Vec3& p, double max_distance) const {
  CW_CHECK(max_distance >= 0.0, "Clearance: max_distance must be >= 0");
  if (!p.allFinite()) return 0.0;
  if (impl_->model == nullptr || max_distance == 0.0) return max_distance;
  if (impl_->SphereCollides(p, kContactRadius)) return 0.0;

  fcl::Transform3d pose = fcl::Transform3d::Identity();
  pose.translation() = p;
  const fcl::Sphered point(0.0);
  fcl::DistanceRequestd request;
  request.enable_nearest_points = false;
  request.enable_signed_distance = false;
  request.rel_err = 0.0;
  request.abs_err = 0.0;
  request.gjk_solver_type = kSolver;
  // Seeding the result with max_distance prunes every BVH node that cannot
  // hold a nearer triangle: the early exit.
  fcl::DistanceResultd result(
      std::min(max_distance, std::numeric_limits<double>::max()));
  const double returned =
      fcl::distance(impl_->model.get(), fcl::Transform3d::Identity(), &point,
                    pose, request, result);
  CW_CHECK(returned == result.min_distance,
           "fcl::distance did not run (unsupported geometry or solver)");
  CW_CHECK(result.min_distance > 0.0,
           "fcl::distance returned no positive distance outside contact");
  return std::min(result.min_distance, max_distance);
}

}  // namespace coverwalk
