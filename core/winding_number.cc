#include "core/winding_number.h"

#include <algorithm>
#include <cmath>

#include "core/parallel_for.h"

namespace coverwalk {

namespace {

// The signed solid angle of triangle t seen from p, by Van Oosterom and
// Strackee: tan(Omega / 2) = a . (b x c) / (|a||b||c| + (a.b)|c| +
// (a.c)|b| + (b.c)|a|); atan2 keeps the quadrant, so Omega is in
// (-2 pi, 2 pi].
double SolidAngle(const TriangleMesh& mesh, int32_t t, const Vec3& p) {
  const Vec3 a = mesh.Corner(t, 0) - p;
  const Vec3 b = mesh.Corner(t, 1) - p;
  const Vec3 c = mesh.Corner(t, 2) - p;
  const double la = a.norm();
  const double lb = b.norm();
  const double lc = c.norm();
  const double numerator = a.dot(b.cross(c));
  const double denominator =
      la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
  return 2.0 * std::atan2(numerator, denominator);
}

constexpr int32_t kLeafTriangles = 8;

}  // namespace

double WindingNumber(const TriangleMesh& mesh, const Vec3& p) {
  double sum = 0.0;
  for (int32_t t = 0; t < mesh.num_triangles(); ++t) {
    sum += SolidAngle(mesh, t, p);
  }
  return sum / (4.0 * kPi);
}

double WindingNumber(const TriangleMesh& mesh,
                     std::span<const int32_t> triangles, const Vec3& p) {
  double sum = 0.0;
  for (int32_t t : triangles) sum += SolidAngle(mesh, t, p);
  return sum / (4.0 * kPi);
}

FastWindingNumber::FastWindingNumber(const TriangleMesh& mesh, double accuracy)
    : mesh_(mesh), accuracy_(accuracy) {
  const int32_t n = mesh.num_triangles();
  order_.resize(static_cast<size_t>(n));
  std::vector<Vec3> centroids(static_cast<size_t>(n));
  for (int32_t t = 0; t < n; ++t) {
    order_[static_cast<size_t>(t)] = t;
    centroids[static_cast<size_t>(t)] =
        (mesh.Corner(t, 0) + mesh.Corner(t, 1) + mesh.Corner(t, 2)) / 3.0;
  }
  clusters_.reserve(static_cast<size_t>(2 * (n / kLeafTriangles + 1)));
  if (n > 0) Build(0, n, centroids);
}

int32_t FastWindingNumber::Build(int32_t first, int32_t last,
                                 std::vector<Vec3>& centroids) {
  const auto id = static_cast<int32_t>(clusters_.size());
  clusters_.emplace_back();
  Cluster cluster;
  cluster.first = first;
  cluster.last = last;
  double total = 0.0;
  Aabb box;
  for (int32_t i = first; i < last; ++i) {
    const int32_t t = order_[static_cast<size_t>(i)];
    const Vec3 a = mesh_.Corner(t, 0);
    const Vec3 area =
        0.5 * (mesh_.Corner(t, 1) - a).cross(mesh_.Corner(t, 2) - a);
    const double weight = area.norm();
    cluster.area += area;
    cluster.centre += weight * centroids[static_cast<size_t>(t)];
    total += weight;
    box.min = box.min.cwiseMin(centroids[static_cast<size_t>(t)]);
    box.max = box.max.cwiseMax(centroids[static_cast<size_t>(t)]);
  }
  cluster.centre = total > 0.0 ? Vec3(cluster.centre / total)
                               : Vec3(0.5 * (box.min + box.max));
  for (int32_t i = first; i < last; ++i) {
    const int32_t t = order_[static_cast<size_t>(i)];
    for (int c = 0; c < 3; ++c) {
      cluster.radius = std::max(cluster.radius,
                                (mesh_.Corner(t, c) - cluster.centre).norm());
    }
  }
  if (last - first > kLeafTriangles) {
    // Median split of the centroids along the box's longest axis.
    int axis = 0;
    (box.max - box.min).maxCoeff(&axis);
    const int32_t middle = first + (last - first) / 2;
    std::nth_element(
        order_.begin() + first, order_.begin() + middle, order_.begin() + last,
        [&](int32_t x, int32_t y) {
          const double cx = centroids[static_cast<size_t>(x)][axis];
          const double cy = centroids[static_cast<size_t>(y)][axis];
          return cx < cy || (cx == cy && x < y);
        });
    cluster.left = Build(first, middle, centroids);
    cluster.right = Build(middle, last, centroids);
  }
  clusters_[static_cast<size_t>(id)] = cluster;
  return id;
}

double FastWindingNumber::operator()(const Vec3& q) const {
  if (clusters_.empty()) return 0.0;
  double sum = 0.0;
  int32_t stack[128];
  int depth = 0;
  stack[depth++] = 0;
  while (depth > 0) {
    const Cluster& c = clusters_[static_cast<size_t>(stack[--depth])];
    const Vec3 r = c.centre - q;
    const double distance = r.norm();
    if (distance > accuracy_ * c.radius) {
      sum += c.area.dot(r) / (distance * distance * distance);
    } else if (c.left < 0) {
      for (int32_t i = c.first; i < c.last; ++i) {
        sum += SolidAngle(mesh_, order_[static_cast<size_t>(i)], q);
      }
    } else {
      stack[depth++] = c.left;
      stack[depth++] = c.right;
    }
  }
  return sum / (4.0 * kPi);
}

std::vector<int32_t> FastWindingNumber::TrianglesNear(const Vec3& q,
                                                      double radius) const {
  std::vector<int32_t> near;
  if (clusters_.empty()) return near;
  int32_t stack[128];
  int depth = 0;
  stack[depth++] = 0;
  while (depth > 0) {
    const Cluster& c = clusters_[static_cast<size_t>(stack[--depth])];
    if ((c.centre - q).norm() > c.radius + radius) continue;
    if (c.left < 0) {
      for (int32_t i = c.first; i < c.last; ++i) {
        near.push_back(order_[static_cast<size_t>(i)]);
      }
    } else {
      stack[depth++] = c.right;
      stack[depth++] = c.left;
    }
  }
  return near;
}

std::vector<double> WindingNumbers(const TriangleMesh& mesh,
                                   std::span<const Vec3> points, int threads) {
  std::vector<double> w(points.size(), 0.0);
  ParallelFor(static_cast<int>(points.size()), threads, [&](int i) {
    w[static_cast<size_t>(i)] = WindingNumber(mesh, points[i]);
  });
  return w;
}

}  // namespace coverwalk
