#include "core/mesh_cleaning.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <unordered_map>
#include <vector>

#include "core/check.h"

namespace coverwalk {
namespace {

uint64_t Mix(uint64_t h, uint64_t v) {
  // splitmix64 finaliser on the running hash: cheap and well spread.
  h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebULL;
  h ^= h >> 31;
  return h;
}

// Exact coordinates as bit patterns; -0.0 is folded into +0.0 so that the
// two zeros, which compare equal, weld.
struct PointKey {
  uint64_t bits[3];
  bool operator==(const PointKey& o) const {
    return bits[0] == o.bits[0] && bits[1] == o.bits[1] && bits[2] == o.bits[2];
  }
};
struct PointKeyHash {
  size_t operator()(const PointKey& k) const {
    return static_cast<size_t>(
        Mix(Mix(Mix(0, k.bits[0]), k.bits[1]), k.bits[2]));
  }
};
PointKey MakePointKey(const Vec3& p) {
  PointKey key;
  for (int axis = 0; axis < 3; ++axis) {
    const double x = p[axis] == 0.0 ? 0.0 : p[axis];
    std::memcpy(&key.bits[axis], &x, sizeof(double));
  }
  return key;
}

struct CellKey {
  int64_t ijk[3];
  bool operator==(const CellKey& o) const {
    return ijk[0] == o.ijk[0] && ijk[1] == o.ijk[1] && ijk[2] == o.ijk[2];
  }
};
struct CellKeyHash {
  size_t operator()(const CellKey& k) const {
    return static_cast<size_t>(Mix(Mix(Mix(0, static_cast<uint64_t>(k.ijk[0])),
                                       static_cast<uint64_t>(k.ijk[1])),
                                   static_cast<uint64_t>(k.ijk[2])));
  }
};

// representative[v] = index (into `mesh.vertices`) of the vertex v welds to;
// representative[v] == v for a representative.
std::vector<int32_t> ExactWeld(const std::vector<Vec3>& vertices) {
  std::vector<int32_t> representative(vertices.size());
  std::unordered_map<PointKey, int32_t, PointKeyHash> first;
  first.reserve(vertices.size());
  for (size_t v = 0; v < vertices.size(); ++v) {
    const auto [it, inserted] =
        first.emplace(MakePointKey(vertices[v]), static_cast<int32_t>(v));
    representative[v] = it->second;
  }
  return representative;
}

std::vector<int32_t> ToleranceWeld(const std::vector<Vec3>& vertices,
                                   double tolerance) {
  std::vector<int32_t> representative(vertices.size());
  if (vertices.empty()) return representative;
  Aabb box;
  for (const Vec3& p : vertices) box.Extend(p);
  // Cells of at least the tolerance, so a match lies in the 27 cells around a
  // vertex; and at most 2^40 per axis, so cell indices fit int64 even for a
  // tolerance far below the coordinates' resolution.
  const double extent = box.Size().maxCoeff();
  // The 1e-6 margin keeps a match at exactly the tolerance from rounding
  // into a cell two away.
  const double cell =
      std::max(tolerance * (1.0 + 1e-6), std::ldexp(extent, -40));
  const auto cell_of = [&](const Vec3& p) {
    CellKey key;
    for (int axis = 0; axis < 3; ++axis) {
      key.ijk[axis] =
          static_cast<int64_t>(std::floor((p[axis] - box.min[axis]) / cell));
    }
    return key;
  };
  const double tolerance2 = tolerance * tolerance;
  std::unordered_map<CellKey, std::vector<int32_t>, CellKeyHash> cells;
  cells.reserve(vertices.size());
  for (size_t v = 0; v < vertices.size(); ++v) {
    const Vec3& p = vertices[v];
    const CellKey home = cell_of(p);
    int32_t best = -1;
    double best_distance2 = 0.0;
    for (int64_t dx = -1; dx <= 1; ++dx) {
      for (int64_t dy = -1; dy <= 1; ++dy) {
        for (int64_t dz = -1; dz <= 1; ++dz) {
          const CellKey key{
              {home.ijk[0] + dx, home.ijk[1] + dy, home.ijk[2] + dz}};
          const auto it = cells.find(key);
          if (it == cells.end()) continue;
          for (int32_t r : it->second) {
            const double d2 = (vertices[r] - p).squaredNorm();
            if (d2 > tolerance2) continue;
            if (best < 0 || d2 < best_distance2 ||
                (d2 == best_distance2 && r < best)) {
              best = r;
              best_distance2 = d2;
            }
          }
        }
      }
    }
    if (best >= 0) {
      representative[v] = best;
    } else {
      representative[v] = static_cast<int32_t>(v);
      cells[home].push_back(static_cast<int32_t>(v));
    }
  }
  return representative;
}

// Whether (a, b, c) is a rotation of its sorted vertices (an even
// permutation), i.e. has the same winding as them. Distinct indices.
bool IsEvenWinding(const Triangle& tri) {
  const int first =
      tri[0] < tri[1] ? (tri[0] < tri[2] ? 0 : 2) : (tri[1] < tri[2] ? 1 : 2);
  return tri[(first + 1) % 3] < tri[(first + 2) % 3];
}

void CheckInput(const TriangleMesh& mesh) {
  const int32_t n = mesh.num_vertices();
  for (const Triangle& tri : mesh.triangles) {
    for (int32_t v : tri) {
      CW_CHECK(v >= 0 && v < n, "mesh cleaning: triangle index out of range");
    }
  }
  for (const Vec3& p : mesh.vertices) {
    CW_CHECK(p.allFinite(), "mesh cleaning: non-finite vertex coordinate");
  }
}

}  // namespace

bool MeshCleaningOptions::IsValid(std::string* error) const {
  const auto fail = [&](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!std::isfinite(weld_tolerance) || weld_tolerance < 0.0) {
    return fail("weld_tolerance = " + std::to_string(weld_tolerance) +
                " m: must be finite and >= 0 (0 welds exactly equal "
                "coordinates only)");
  }
  if (!std::isfinite(min_triangle_area) || min_triangle_area < 0.0) {
    return fail("min_triangle_area = " + std::to_string(min_triangle_area) +
                " m^2: must be finite and >= 0");
  }
  return true;
}

TriangleMesh WeldVertices(const TriangleMesh& mesh, double weld_tolerance,
                          int64_t* welded_vertices) {
  CW_CHECK(std::isfinite(weld_tolerance) && weld_tolerance >= 0.0,
           "WeldVertices: tolerance must be finite and >= 0");
  CheckInput(mesh);
  const std::vector<int32_t> representative =
      weld_tolerance > 0.0 ? ToleranceWeld(mesh.vertices, weld_tolerance)
                           : ExactWeld(mesh.vertices);
  // Representatives are compacted in input order; a representative always
  // precedes (or is) every vertex that welds to it.
  std::vector<int32_t> new_index(mesh.vertices.size(), -1);
  TriangleMesh welded;
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (representative[v] == static_cast<int32_t>(v)) {
      new_index[v] = welded.num_vertices();
      welded.vertices.push_back(mesh.vertices[v]);
    } else {
      new_index[v] = new_index[representative[v]];
    }
  }
  welded.triangles.reserve(mesh.triangles.size());
  for (const Triangle& tri : mesh.triangles) {
    welded.triangles.push_back(
        {new_index[tri[0]], new_index[tri[1]], new_index[tri[2]]});
  }
  if (welded_vertices != nullptr) {
    *welded_vertices = mesh.num_vertices() - welded.num_vertices();
  }
  return welded;
}

TriangleMesh CleanMesh(const TriangleMesh& mesh,
                       const MeshCleaningOptions& options,
                       MeshCleaningReport* report) {
  std::string error;
  CW_CHECK(options.IsValid(&error), error.c_str());
  MeshCleaningReport counts;
  counts.input_vertices = mesh.num_vertices();
  counts.input_triangles = mesh.num_triangles();

  const TriangleMesh welded =
      WeldVertices(mesh, options.weld_tolerance, &counts.welded_vertices);

  // Degenerate triangles first, so a degenerate triangle never "keeps" a
  // duplicate group.
  struct Candidate {
    Triangle sorted;
    int32_t triangle;
  };
  std::vector<Candidate> candidates;
  candidates.reserve(welded.triangles.size());
  for (int32_t t = 0; t < welded.num_triangles(); ++t) {
    const Triangle& tri = welded.triangles[t];
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] ||
        welded.TriangleArea(t) <= options.min_triangle_area) {
      ++counts.degenerate_triangles;
      continue;
    }
    Triangle sorted = tri;
    std::sort(sorted.begin(), sorted.end());
    candidates.push_back({sorted, t});
  }
  // Sorting by (vertex set, input index) puts the first of every duplicate
  // group in front of the others.
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) {
              if (a.sorted != b.sorted) return a.sorted < b.sorted;
              return a.triangle < b.triangle;
            });
  std::vector<uint8_t> keep(welded.triangles.size(), 0);
  for (size_t begin = 0; begin < candidates.size();) {
    size_t end = begin + 1;
    while (end < candidates.size() &&
           candidates[end].sorted == candidates[begin].sorted) {
      ++end;
    }
    const int64_t size = static_cast<int64_t>(end - begin);
    if (!options.cancel_opposite_pairs || size == 1) {
      keep[candidates[begin].triangle] = 1;
      counts.duplicate_triangles += size - 1;
    } else {
      int64_t even = 0;
      for (size_t i = begin; i < end; ++i) {
        even += IsEvenWinding(welded.triangles[candidates[i].triangle]);
      }
      const int64_t odd = size - even;
      const int64_t pairs = std::min(even, odd);
      counts.cancelled_triangles += 2 * pairs;
      if (even != odd) {
        // Keep the first triangle of the winding that outnumbers the other.
        const bool keep_even = even > odd;
        for (size_t i = begin; i < end; ++i) {
          const int32_t t = candidates[i].triangle;
          if (IsEvenWinding(welded.triangles[t]) == keep_even) {
            keep[t] = 1;
            break;
          }
        }
        counts.duplicate_triangles += size - 2 * pairs - 1;
      }
    }
    begin = end;
  }

  std::vector<int32_t> new_index(welded.vertices.size(), -1);
  for (int32_t t = 0; t < welded.num_triangles(); ++t) {
    if (!keep[t]) continue;
    for (int32_t v : welded.triangles[t]) new_index[v] = 0;
  }
  TriangleMesh cleaned;
  for (size_t v = 0; v < welded.vertices.size(); ++v) {
    if (new_index[v] < 0) {
      ++counts.unused_vertices;
      continue;
    }
    new_index[v] = cleaned.num_vertices();
    cleaned.vertices.push_back(welded.vertices[v]);
  }
  cleaned.triangles.reserve(candidates.size());
  for (int32_t t = 0; t < welded.num_triangles(); ++t) {
    if (!keep[t]) continue;
    const Triangle& tri = welded.triangles[t];
    cleaned.triangles.push_back(
        {new_index[tri[0]], new_index[tri[1]], new_index[tri[2]]});
  }

  counts.output_vertices = cleaned.num_vertices();
  counts.output_triangles = cleaned.num_triangles();
  CW_DCHECK(counts.output_vertices == counts.input_vertices -
                                          counts.welded_vertices -
                                          counts.unused_vertices);
  CW_DCHECK(counts.output_triangles ==
            counts.input_triangles - counts.degenerate_triangles -
                counts.duplicate_triangles - counts.cancelled_triangles);
  if (report != nullptr) *report = counts;
  return cleaned;
}

std::string MeshCleaningReport::OneLine() const {
  char buffer[384];
  std::snprintf(buffer, sizeof(buffer),
                "%lld -> %lld vertices (%lld welded, %lld unused), "
                "%lld -> %lld triangles (%lld degenerate, %lld duplicate, "
                "%lld in cancelled opposite pairs)",
                static_cast<long long>(input_vertices),
                static_cast<long long>(output_vertices),
                static_cast<long long>(welded_vertices),
                static_cast<long long>(unused_vertices),
                static_cast<long long>(input_triangles),
                static_cast<long long>(output_triangles),
                static_cast<long long>(degenerate_triangles),
                static_cast<long long>(duplicate_triangles),
                static_cast<long long>(cancelled_triangles));
  return buffer;
}

}  // namespace coverwalk
