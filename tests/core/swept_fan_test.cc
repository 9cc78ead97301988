// The single-precision swept-fan filter (SweptFanFilter, through
// SonarModel::SweptFanPoses) drops no node the exact test accepts: on clouds
// where float rounding, shear and boundaries are at their worst, the kernel's
// poses equal an exhaustive scan of every node with the exact
// double-precision definition (crossing time, then SonarModel::InFan at the
// pose there), with no tree and no filter.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "core/node_index.h"
#include "core/ray_caster.h"
#include "core/sonar_model.h"
#include "core/structure.h"

namespace coverwalk {
namespace {

class Rng {
 public:
  explicit Rng(uint64_t seed) : rng_(seed) {}
  double Uniform(double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(rng_() >> 11) * 0x1.0p-53);
  }
  Vec3 InBox(const Vec3& lo, const Vec3& hi) {
    return Vec3(Uniform(lo.x(), hi.x()), Uniform(lo.y(), hi.y()),
                Uniform(lo.z(), hi.z()));
  }
  Vec3 Direction() {
    Vec3 d;
    do {
      d = InBox(Vec3::Constant(-1), Vec3::Constant(1));
    } while (d.norm() < 0.1 || d.norm() > 1.0);
    return d.normalized();
  }

 private:
  std::mt19937_64 rng_;
};

// Loose nodes (no triangles) and the sonar over them.
class Cloud {
 public:
  explicit Cloud(const std::vector<Vec3>& positions,
                 const SonarOptions& options = SonarOptions()) {
    for (const Vec3& p : positions) {
      structure_.nodes.push_back({p, Vec3(0, 0, 1), -1});
    }
    index_ = std::make_unique<NodeIndex>(positions);
    // One plate far from every test: nothing blocks a sight line (the
    // filter casts none anyway).
    TriangleMesh plate;
    plate.vertices = {Vec3(9e5, 9e5, 9e5), Vec3(9e5 + 1, 9e5, 9e5),
                      Vec3(9e5, 9e5 + 1, 9e5)};
    plate.triangles = {{0, 1, 2}};
    rays_ = std::make_unique<RayCaster>(plate);
    sonar_ = std::make_unique<SonarModel>(options, structure_, *index_, *rays_);
  }
  const SonarModel& sonar() const { return *sonar_; }
  const Structure& structure() const { return structure_; }

 private:
  Structure structure_;
  std::unique_ptr<NodeIndex> index_;
  std::unique_ptr<RayCaster> rays_;
  std::unique_ptr<SonarModel> sonar_;
};

// Every node whose fan crossing on the arc passes the exact test.
std::vector<int32_t> Exhaustive(const Cloud& cloud, const Configuration& from,
                                const Configuration& to, double yaw) {
  const SonarFrame frame = SonarFrame::FromYawPitch(yaw, to.pitch);
  const Vec3 dp = to.position - from.position;
  const double denom = frame.normal.dot(dp);
  std::vector<int32_t> seen;
  for (int32_t k = 0; k < cloud.structure().size(); ++k) {
    const Vec3& s = cloud.structure().nodes[k].position;
    const double t = frame.normal.dot(s - from.position) / denom;
    if (!(t >= 0.0 && t <= 1.0)) continue;
    const SonarPose pose{from.position + t * dp, yaw, to.pitch};
    if (cloud.sonar().InFan(pose, k)) seen.push_back(k);
  }
  return seen;
}

// Compares the kernel with the scan on one arc; returns the nodes seen.
size_t ExpectSameAsExhaustive(const Cloud& cloud, const Configuration& from,
                              const Configuration& to, const char* what,
                              int arc) {
  const double yaw = ArcYaw(from.position, to.position, 0.0);
  std::vector<int32_t> nodes;
  std::vector<Vec3> positions, targets;
  cloud.sonar().SweptFanPoses(from, to, yaw, &nodes, &positions, nullptr,
                              &targets);
  const std::vector<int32_t> expected = Exhaustive(cloud, from, to, yaw);
  EXPECT_EQ(nodes, expected) << what << ", arc " << arc;
  EXPECT_EQ(positions.size(), nodes.size());
  EXPECT_EQ(targets.size(), nodes.size());
  for (size_t i = 0; i < nodes.size() && i < targets.size(); ++i) {
    EXPECT_EQ(targets[i], cloud.structure().nodes[nodes[i]].position);
  }
  return expected.size();
}

std::vector<Vec3> RandomCloud(Rng& rng, int n, const Vec3& center,
                              double half_size) {
  std::vector<Vec3> points;
  for (int i = 0; i < n; ++i) {
    points.push_back(center + rng.InBox(Vec3::Constant(-half_size),
                                        Vec3::Constant(half_size)));
  }
  return points;
}

TEST(SweptFanFilter, KeepsEveryNodeOfRandomArcsThroughARandomCloud) {
  for (uint64_t seed : {1u, 2u, 3u}) {
    Rng rng(seed);
    const Cloud cloud(RandomCloud(rng, 4000, Vec3::Zero(), 12.0));
    size_t seen = 0;
    for (int a = 0; a < 300; ++a) {
      Configuration from{rng.InBox(Vec3::Constant(-14), Vec3::Constant(14)),
                         0.0};
      Configuration to{from.position + rng.Uniform(0.3, 8.0) * rng.Direction(),
                       rng.Uniform(-kPi / 2, kPi / 2)};
      seen += ExpectSameAsExhaustive(cloud, from, to, "random cloud", a);
    }
    EXPECT_GT(seen, 1500u) << "seed " << seed;  // not a vacuous comparison
  }
}

TEST(SweptFanFilter, KeepsEveryNodeFarFromTheOrigin) {
  // Float data are relative to the index's origin, the arc start is not:
  // kilometres from the world origin the rounding margins must still hold.
  for (uint64_t seed : {4u, 5u}) {
    Rng rng(seed);
    const Vec3 far(1.0e4, -2.5e4, 3.0e3);
    const Cloud cloud(RandomCloud(rng, 3000, far, 15.0));
    size_t seen = 0;
    for (int a = 0; a < 240; ++a) {
      Configuration from{
          far + rng.InBox(Vec3::Constant(-17), Vec3::Constant(17)), 0.0};
      Configuration to{from.position + rng.Uniform(0.3, 8.0) * rng.Direction(),
                       rng.Uniform(-kPi / 2, kPi / 2)};
      seen += ExpectSameAsExhaustive(cloud, from, to, "far cloud", a);
    }
    EXPECT_GT(seen, 600u) << "seed " << seed;
  }
}

TEST(SweptFanFilter, KeepsEveryNodeWhenTheMoveNearlyLiesInTheFanPlane) {
  // A dense flat patch, and moves tilted off the fan plane by 1e-2 to 1e-7
  // rad: the sheared fan coordinates grow as 1 / tilt.
  std::vector<Vec3> patch;
  for (int i = 0; i < 80; ++i) {
    for (int j = 0; j < 80; ++j) patch.emplace_back(0.1 * i, 0.1 * j, 0.0);
  }
  const Cloud cloud(patch);
  Rng rng(6);
  size_t seen = 0;
  int arc = 0;
  for (double tilt : {1e-2, 1e-3, 1e-5, 1e-7}) {
    for (int a = 0; a < 40; ++a, ++arc) {
      // Heading x, sonar pitched by `pitch`: the fan plane contains the
      // forward axis (cos p, 0, sin p); move along it, tilted by `tilt`.
      const double pitch = rng.Uniform(-1.2, -0.3);
      const double elevation = pitch + (a % 2 == 0 ? tilt : -tilt);
      Configuration from{
          Vec3(rng.Uniform(-6, 2), rng.Uniform(1, 7), rng.Uniform(2, 7)), 0.0};
      const Vec3 along(std::cos(elevation), 0.0, std::sin(elevation));
      Configuration to{from.position + rng.Uniform(1, 6) * along, pitch};
      seen += ExpectSameAsExhaustive(cloud, from, to, "near-parallel", arc);
    }
  }
  EXPECT_GT(seen, 50u);
}

TEST(SweptFanFilter, KeepsNodesPlacedOnTheFanBoundaries) {
  // Nodes put exactly (up to one rounding) on the edges of what the fan
  // sweeps: at max and min range, on both field-of-view edges, and at the
  // crossing times 0 and 1. Whatever the exact test decides for each, the
  // filter must agree.
  SonarOptions options;
  options.min_range = 1.5;
  Rng rng(7);
  for (int a = 0; a < 30; ++a) {
    Configuration from{rng.InBox(Vec3::Constant(-3), Vec3::Constant(3)), 0.0};
    Configuration to{from.position + rng.Uniform(0.5, 6.0) * rng.Direction(),
                     rng.Uniform(-kPi / 2, kPi / 2)};
    const double yaw = ArcYaw(from.position, to.position, 0.0);
    const SonarFrame frame = SonarFrame::FromYawPitch(yaw, to.pitch);
    const Vec3 dp = to.position - from.position;
    if (std::abs(frame.normal.dot(dp)) < 1e-3 * dp.norm()) continue;
    const double half_fov = 0.5 * DegToRad(options.field_of_view_deg);
    std::vector<Vec3> nodes;
    for (double t : {0.0, 1.0, rng.Uniform(0, 1), rng.Uniform(0, 1)}) {
      const Vec3 p = from.position + t * dp;
      for (double range : {options.min_range, options.max_range,
                           rng.Uniform(options.min_range, options.max_range)}) {
        for (double angle :
             {-half_fov, half_fov, rng.Uniform(-half_fov, half_fov)}) {
          nodes.push_back(p + range * (std::cos(angle) * frame.forward +
                                       std::sin(angle) * frame.lateral));
        }
      }
    }
    const Cloud cloud(nodes, options);
    const size_t seen = ExpectSameAsExhaustive(cloud, from, to, "boundary", a);
    EXPECT_GT(seen, 0u) << "arc " << a;
  }
}

TEST(SweptFanFilter, KeepsEveryNodeOfDegenerateClouds) {
  // One point, the same point many times, and points on one line: tree
  // boxes of zero size along some or all axes.
  std::vector<std::vector<Vec3>> clouds;
  clouds.push_back({Vec3(2.0, -1.0, -4.0)});
  clouds.push_back(std::vector<Vec3>(60, Vec3(1.0 / 3.0, 2.0, -5.0)));
  std::vector<Vec3> line;
  for (int i = 0; i < 200; ++i) line.emplace_back(-10.0 + 0.1 * i, 0.5, -4.0);
  clouds.push_back(line);
  Rng rng(8);
  for (size_t c = 0; c < clouds.size(); ++c) {
    const Cloud cloud(clouds[c]);
    size_t seen = 0;
    for (int a = 0; a < 300; ++a) {
      // Arcs above the points, sonar looking down-ish.
      Configuration from{rng.InBox(Vec3(-10, -6, -1), Vec3(10, 6, 4)), 0.0};
      Configuration to{from.position + rng.Uniform(0.5, 8.0) * rng.Direction(),
                       rng.Uniform(-kPi / 2, 0.0)};
      seen += ExpectSameAsExhaustive(cloud, from, to, "degenerate cloud", a);
    }
    EXPECT_GT(seen, 0u) << "cloud " << c;
  }
}

}  // namespace
}  // namespace coverwalk
