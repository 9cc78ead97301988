#include "core/node_index.h"

#include <gtest/gtest.h>

#include <random>

namespace coverwalk {
namespace {

std::vector<Vec3> RandomPoints(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto u = [&] { return -10.0 + 20.0 * (static_cast<double>(rng() >> 11) * 0x1.0p-53); };
  std::vector<Vec3> points;
  for (int i = 0; i < n; ++i) points.emplace_back(u(), u(), u());
  return points;
}

TEST(NodeIndex, RadiusSearchEqualsBruteForceOverSeveralSeeds) {
  for (uint64_t seed : {1u, 2u, 3u}) {
    const std::vector<Vec3> points = RandomPoints(3000, seed);
    const NodeIndex index(points);
    const std::vector<Vec3> queries = RandomPoints(50, seed + 100);
    std::vector<int32_t> ids;
    for (const Vec3& q : queries) {
      for (double radius : {0.0, 1.0, 4.0, 30.0}) {
        index.RadiusSearch(q, radius, &ids);
        std::vector<int32_t> expected;
        for (int32_t i = 0; i < static_cast<int32_t>(points.size()); ++i) {
          if ((points[i] - q).norm() <= radius) expected.push_back(i);
        }
        ASSERT_EQ(ids, expected) << "seed " << seed << " radius " << radius;
      }
    }
  }
}

TEST(NodeIndex, SegmentSearchEqualsBruteForceOverSeveralSeeds) {
  for (uint64_t seed : {4u, 5u, 6u}) {
    const std::vector<Vec3> points = RandomPoints(3000, seed);
    const NodeIndex index(points);
    const std::vector<Vec3> ends = RandomPoints(80, seed + 100);
    std::vector<int32_t> ids;
    int64_t found = 0;
    for (size_t k = 0; k + 1 < ends.size(); k += 2) {
      index.SegmentSearch(ends[k], ends[k + 1], 3.0, &ids);
      std::vector<int32_t> expected;
      for (int32_t i = 0; i < static_cast<int32_t>(points.size()); ++i) {
        if (PointSegmentDistance(points[i], ends[k], ends[k + 1]) <= 3.0) {
          expected.push_back(i);
        }
      }
      ASSERT_EQ(ids, expected) << "seed " << seed << " segment " << k;
      found += static_cast<int64_t>(ids.size());
    }
    EXPECT_GT(found, 1000);
  }
}

TEST(NodeIndex, BallIsClosed) {
  const NodeIndex index({Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 3, 0)});
  std::vector<int32_t> ids;
  index.RadiusSearch(Vec3::Zero(), 2.0, &ids);
  EXPECT_EQ(ids, (std::vector<int32_t>{0, 1}));
  index.SegmentSearch(Vec3(-1, 0, 0), Vec3(1, 0, 0), 1.0, &ids);
  EXPECT_EQ(ids, (std::vector<int32_t>{0, 1}));
}

// Clouds that stress the tree's single-precision, outward-rounded bounds:
// uniform, kilometres from the origin, flat, and with repeated points.
std::vector<std::vector<Vec3>> AwkwardClouds() {
  std::vector<std::vector<Vec3>> clouds;
  clouds.push_back(RandomPoints(2000, 11));
  std::vector<Vec3> far = RandomPoints(2000, 12);
  for (Vec3& p : far) p = Vec3(3.0e4, -1.0e4, 7.0e3) + 0.01 * p;
  clouds.push_back(far);
  std::vector<Vec3> flat = RandomPoints(1500, 13);
  for (Vec3& p : flat) p.z() = 2.5;
  clouds.push_back(flat);
  std::vector<Vec3> repeated(300, Vec3(1.0 / 3.0, -2.0 / 7.0, 5.0));
  for (const Vec3& p : RandomPoints(300, 14)) repeated.push_back(p);
  clouds.push_back(repeated);
  return clouds;
}

TEST(NodeIndex, EveryPointLiesInTheBoundsOfAllItsTreeNodes) {
  for (const std::vector<Vec3>& points : AwkwardClouds()) {
    for (int leaf_size : {1, 5, NodeIndex::kDefaultLeafSize}) {
      const NodeIndex index(points, leaf_size);
      for (int32_t i = 0; i < index.size(); i += 7) {
        const Vec3& p = points[i];
        // Descend only into bounds that hold p: p must still be found.
        bool found = false;
        index.Visit(
            [&](const Vec3& c, double r, const Vec3& k) {
              return ((p - c).cwiseAbs().array() <= k.array()).all() &&
                     (p - c).norm() <= r;
            },
            [&](int32_t id, const Vec3&) { found = found || id == i; });
        EXPECT_TRUE(found) << "point " << i << ", leaf size " << leaf_size;
      }
    }
  }
}

TEST(NodeIndex, WideWalkHandsOutEveryPointOnceWithItsSinglePrecisionCopy) {
  for (const std::vector<Vec3>& points : AwkwardClouds()) {
    const NodeIndex index(points);
    std::vector<int> times(points.size(), 0);
    index.VisitWide(
        [](const NodeIndex::Children&) { return 0xfu; },
        [&](const NodeIndex::LeafPoints& leaf) {
          EXPECT_GE(leaf.count, 1);
          EXPECT_LE(leaf.count, NodeIndex::kDefaultLeafSize);
          EXPECT_EQ(leaf.num_blocks,
                    (leaf.count + NodeIndex::kBlock - 1) / NodeIndex::kBlock);
          for (int32_t i = 0; i < leaf.count; ++i) {
            const NodeIndex::Block& block = leaf.blocks[i / NodeIndex::kBlock];
            const int lane = i % NodeIndex::kBlock;
            const int32_t id = block.id[lane];
            ASSERT_GE(id, 0);
            ASSERT_LT(id, index.size());
            ++times[id];
            EXPECT_EQ(leaf.points[i], points[id]);
            const Vec3 single(block.x[lane], block.y[lane], block.z[lane]);
            const Vec3 relative = points[id] - index.origin();
            EXPECT_LE((single - relative).cwiseAbs().maxCoeff(),
                      1e-6 * (1.0 + relative.cwiseAbs().maxCoeff()));
            EXPECT_LE(single.cwiseAbs().maxCoeff(), index.max_abs_coordinate());
          }
        });
    for (size_t id = 0; id < points.size(); ++id) {
      EXPECT_EQ(times[id], 1) << "point " << id;
    }
  }
}

TEST(NodeIndex, RejectsLeafSizesBelowOne) {
  EXPECT_DEATH(NodeIndex(RandomPoints(10, 1), 0), "leaf_size");
}

TEST(NodeIndex, EmptyIndexFindsNothing) {
  const NodeIndex index({});
  std::vector<int32_t> ids = {7};
  index.RadiusSearch(Vec3::Zero(), 5.0, &ids);
  EXPECT_TRUE(ids.empty());
  index.SegmentSearch(Vec3::Zero(), Vec3::Ones(), 5.0, &ids);
  EXPECT_TRUE(ids.empty());
}

}  // namespace
}  // namespace coverwalk
