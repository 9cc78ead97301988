// ObserveArc against an independent brute-force reference on random arcs
// around the paper's sphere and the random cubes.
//
// The reference shares no code path with ObserveArc past the frame: it scans
// every structure node (no spatial index), finds fan-plane crossings by
// sampling n.(s - p(t)) densely in t and bisecting each sign change, tests the
// field of view with atan2 and range with norms at the crossing, and casts
// one sight line at a time (RayCaster::Occluded, not the batched stream).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/inspection_problem.h"
#include "core/procedural_structures.h"
#include "core/scene.h"
#include "core/sonar_model.h"
#include "core/structure.h"

namespace coverwalk {
namespace {

std::vector<int32_t> BruteForceObserve(const Structure& structure,
                                       const RayCaster& rays,
                                       const SonarOptions& options,
                                       const Configuration& from,
                                       const Configuration& to) {
  const double yaw = ArcYaw(from.position, to.position, 0.0);
  const SonarFrame frame = SonarFrame::FromYawPitch(yaw, to.pitch);
  const double half_fov = 0.5 * DegToRad(options.field_of_view_deg);
  auto p_at = [&](double t) {
    return Vec3(from.position + t * (to.position - from.position));
  };
  constexpr int kSamples = 400;
  std::vector<int32_t> observed;
  for (int32_t k = 0; k < structure.size(); ++k) {
    const Vec3& s = structure.nodes[k].position;
    auto g = [&](double t) { return frame.normal.dot(s - p_at(t)); };
    bool seen = false;
    double t_prev = 0.0, g_prev = g(0.0);
    for (int i = 1; i <= kSamples && !seen; ++i) {
      const double t = static_cast<double>(i) / kSamples;
      const double g_t = g(t);
      if ((g_prev <= 0.0 && g_t >= 0.0) || (g_prev >= 0.0 && g_t <= 0.0)) {
        if (g_prev == 0.0 && g_t == 0.0) break;  // parallel: sweeps nothing
        double lo = t_prev, hi = t;
        for (int it = 0; it < 80; ++it) {
          const double mid = 0.5 * (lo + hi);
          ((g(lo) <= 0.0) == (g(mid) <= 0.0) ? lo : hi) = mid;
        }
        const Vec3 p = p_at(0.5 * (lo + hi));
        const Vec3 d = s - p;
        const double range = d.norm();
        const double angle =
            std::atan2(frame.lateral.dot(d), frame.forward.dot(d));
        seen = range >= options.min_range && range <= options.max_range &&
               std::abs(angle) <= half_fov && !rays.Occluded(p, s);
      }
      t_prev = t;
      g_prev = g_t;
    }
    if (seen) observed.push_back(k);
  }
  return observed;
}

std::unique_ptr<InspectionProblem> Problem(TriangleMesh mesh, double spacing) {
  std::vector<ScenePart> parts(1);
  parts[0].name = "structure";
  parts[0].mesh = std::move(mesh);
  StructureOptions structure;
  structure.spacing = spacing;
  return std::make_unique<InspectionProblem>(std::move(parts), structure,
                                             SonarOptions(), VehicleOptions());
}

// Arcs of 0.5-6 m between random points of `box` at least `keep_out` from the
// origin-centred structure, with random pitch: the kind a roadmap makes.
void CompareOnRandomArcs(const InspectionProblem& f, const Aabb& box, uint64_t seed,
                         int arcs, int64_t* total_observed) {
  std::mt19937_64 rng(seed);
  auto uniform = [&](double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
  };
  const Aabb bounds = f.scene().Bounds();
  for (int a = 0; a < arcs; ++a) {
    Configuration from, to;
    do {
      from.position = Vec3(uniform(box.min.x(), box.max.x()),
                           uniform(box.min.y(), box.max.y()),
                           uniform(box.min.z(), box.max.z()));
    } while (bounds.Grown(0.5).Contains(from.position));
    const Vec3 dir = Vec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    to.position = from.position + uniform(0.5, 6.0) * dir.normalized();
    to.pitch = uniform(-kPi / 2, kPi / 2);
    const auto fast = f.sonar().ObserveArc(from, to);
    const auto reference = BruteForceObserve(
        f.structure(), f.scene().rays(), f.sonar().options(), from, to);
    ASSERT_EQ(fast, reference) << "seed " << seed << " arc " << a;
    *total_observed += static_cast<int64_t>(fast.size());
  }
}

TEST(ObserveArcReference, MatchesBruteForceOnRandomArcsAroundTheSphere) {
  UvSphereOptions sphere;  // radius 5 m: the paper's sphere scaled to 10 m
  const auto f = Problem(MakeUvSphere(sphere), 0.5);
  int64_t observed = 0;
  for (uint64_t seed : {1u, 2u, 3u}) {
    CompareOnRandomArcs(*f, Aabb(Vec3::Constant(-13), Vec3::Constant(13)), seed,
                        60, &observed);
  }
  // The comparison is not vacuous: the arcs see a good many nodes.
  EXPECT_GT(observed, 500);
}

TEST(ObserveArcReference, MatchesBruteForceOnRandomArcsAroundTheCubes) {
  RandomCubesOptions cubes;
  const auto f = Problem(MakeRandomCubes(cubes), 0.25);
  int64_t observed = 0;
  for (uint64_t seed : {4u, 5u, 6u}) {
    CompareOnRandomArcs(*f, f->scene().Bounds().Grown(6.0), seed, 60,
                        &observed);
  }
  EXPECT_GT(observed, 200);
}

}  // namespace
}  // namespace coverwalk
