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
