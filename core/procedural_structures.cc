#include "core/procedural_structures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <vector>

#include "core/check.h"
#include "core/errors.h"

namespace coverwalk {
namespace {

constexpr int64_t kMaxTriangles = std::numeric_limits<int32_t>::max();

bool Fail(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

bool IsFinite(const Vec3& v) { return v.allFinite(); }

// ---- Interwoven tubes: the centre line of tube 0 and its derivatives. ----

struct WeaveShape {
  double a;   // plan-radial amplitude [m]
  double b;   // vertical amplitude [m]
  double r0;  // mean plan radius [m]
  int m;      // waves per loop
};

WeaveShape ShapeOf(const InterwovenTubesOptions& o) {
  const double half = 0.5 * o.size;
  WeaveShape s;
  s.a = 0.25 * half;
  s.b = 1.5 * s.a;
  s.r0 = half - s.a;
  s.m = o.waves;
  return s;
}

// c_0(theta) and its first two derivatives with respect to theta.
void CentreLine(const WeaveShape& s, double theta, Vec3* c, Vec3* d1,
                Vec3* d2) {
  const double psi = s.m * theta;
  const double m = s.m;
  const double rho = s.r0 + s.a * std::cos(psi);
  const double rho1 = -s.a * m * std::sin(psi);
  const double rho2 = -s.a * m * m * std::cos(psi);
  const double ct = std::cos(theta), st = std::sin(theta);
  *c = Vec3(rho * ct, rho * st, s.b * std::sin(psi));
  if (d1 != nullptr) {
    *d1 = Vec3(rho1 * ct - rho * st, rho1 * st + rho * ct,
               s.b * m * std::cos(psi));
  }
  if (d2 != nullptr) {
    *d2 = Vec3(rho2 * ct - 2.0 * rho1 * st - rho * ct,
               rho2 * st + 2.0 * rho1 * ct - rho * st,
               -s.b * m * m * std::sin(psi));
  }
}

double Theta(int k, int along) { return 2.0 * kPi * k / along; }

// Ring centres of tube 0 (unscaled).
std::vector<Vec3> CentrePolyline(const WeaveShape& s, int along) {
  std::vector<Vec3> points(along);
  for (int k = 0; k < along; ++k) {
    CentreLine(s, Theta(k, along), &points[k], nullptr, nullptr);
  }
  return points;
}

// Rotation that maps tube 0 onto tube i.
Eigen::Matrix3d TubeRotation(int i, int tubes, int waves) {
  const double angle = 2.0 * kPi * i / (static_cast<double>(tubes) * waves);
  return Eigen::AngleAxisd(angle, Vec3::UnitZ()).toRotationMatrix();
}

// Distance between segments [p0, p1] and [q0, q1] (closest points by the
// clamped solution of the 2x2 normal equations; degenerate segments allowed).
double SegmentSegmentDistance(const Vec3& p0, const Vec3& p1, const Vec3& q0,
                              const Vec3& q1) {
  const Vec3 d1 = p1 - p0;
  const Vec3 d2 = q1 - q0;
  const Vec3 r = p0 - q0;
  const double a = d1.squaredNorm();
  const double e = d2.squaredNorm();
  const double f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a <= 0.0 && e <= 0.0) return r.norm();
  if (a <= 0.0) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 0.0) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p0 + s * d1) - (q0 + t * d2)).norm();
}

// Clearance between closed polylines (unscaled), pruning segment pairs whose
// bounding spheres are already farther apart than the best distance.
double PolylineDistance(const std::vector<Vec3>& p,
                        const std::vector<Vec3>& q) {
  const int np = static_cast<int>(p.size());
  const int nq = static_cast<int>(q.size());
  std::vector<Vec3> q_mid(nq);
  std::vector<double> q_half(nq);
  for (int j = 0; j < nq; ++j) {
    const Vec3& a = q[j];
    const Vec3& b = q[(j + 1) % nq];
    q_mid[j] = 0.5 * (a + b);
    q_half[j] = 0.5 * (b - a).norm();
  }
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < np; ++i) {
    const Vec3& a = p[i];
    const Vec3& b = p[(i + 1) % np];
    const Vec3 mid = 0.5 * (a + b);
    const double half = 0.5 * (b - a).norm();
    for (int j = 0; j < nq; ++j) {
      if ((mid - q_mid[j]).norm() - half - q_half[j] >= best) continue;
      best =
          std::min(best, SegmentSegmentDistance(a, b, q[j], q[(j + 1) % nq]));
    }
  }
  return best;
}

// Smallest radius of curvature of c_0 (unscaled), sampled densely.
double MinCurvatureRadius(const WeaveShape& s, int along) {
  const int samples = std::max(4096, 16 * along);
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < samples; ++k) {
    Vec3 c, d1, d2;
    CentreLine(s, Theta(k, samples), &c, &d1, &d2);
    const double speed = d1.norm();
    const double bend = d1.cross(d2).norm();
    if (bend > 0.0) best = std::min(best, speed * speed * speed / bend);
  }
  return best;
}

// The checks InterwovenTubesClearance needs, shared with IsValid.
bool TubeShapeIsValid(const InterwovenTubesOptions& o, std::string* error) {
  std::ostringstream msg;
  msg << "InterwovenTubesOptions.";
  if (o.tubes < 2 || o.tubes > 4096) {
    msg << "tubes = " << o.tubes << ": accepted 2..4096";
    return Fail(error, msg.str());
  }
  if (!std::isfinite(o.size) || !(o.size > 0.0)) {
    msg << "size = " << o.size << ": must be finite and > 0 [m]";
    return Fail(error, msg.str());
  }
  if (o.waves < 1 || o.waves > 1000000) {
    msg << "waves = " << o.waves << ": accepted 1..1000000";
    return Fail(error, msg.str());
  }
  if (o.along < 8 || o.along < 4 * static_cast<int64_t>(o.waves)) {
    msg << "along = " << o.along << ": must be >= 8 and >= 4 * waves = "
        << 4 * static_cast<int64_t>(o.waves)
        << " (at least 4 segments per wave)";
    return Fail(error, msg.str());
  }
  if (!std::isfinite(o.scale) || !(o.scale > 0.0)) {
    msg << "scale = " << o.scale << ": must be finite and > 0";
    return Fail(error, msg.str());
  }
  return true;
}

}  // namespace

// ---------------------------------------------------------------- sphere --

bool UvSphereOptions::IsValid(std::string* error) const {
  std::ostringstream msg;
  msg << "UvSphereOptions.";
  if (!std::isfinite(radius) || !(radius > 0.0)) {
    msg << "radius = " << radius << ": must be finite and > 0 [m]";
    return Fail(error, msg.str());
  }
  if (segments < 3) {
    msg << "segments = " << segments << ": must be >= 3";
    return Fail(error, msg.str());
  }
  if (rings < 1) {
    msg << "rings = " << rings << ": must be >= 1";
    return Fail(error, msg.str());
  }
  if (2 * static_cast<int64_t>(segments) * (static_cast<int64_t>(rings) + 1) >
      kMaxTriangles) {
    msg << "segments = " << segments << ", rings = " << rings
        << ": 2 * segments * (rings + 1) triangles must fit in int32";
    return Fail(error, msg.str());
  }
  if (!IsFinite(center)) {
    msg << "center = (" << center.transpose() << "): must be finite [m]";
    return Fail(error, msg.str());
  }
  return true;
}

TriangleMesh MakeBox(const Aabb& box) {
  if (box.IsEmpty() || !(box.Size().array() > 0.0).all() ||
      !box.min.allFinite() || !box.max.allFinite()) {
    throw InputError("box: min must be below max on every axis");
  }
  TriangleMesh mesh;
  const Vec3 size = box.Size();
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.push_back(
        box.min + Vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1).cwiseProduct(size));
  }
  // Quads wound outwards: -z, +z, -y, +y, -x, +x.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.triangles.push_back({q[0], q[1], q[2]});
    mesh.triangles.push_back({q[0], q[2], q[3]});
  }
  return mesh;
}

TriangleMesh MakeUvSphere(const UvSphereOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(error);
  const int segs = options.segments;
  const int rings = options.rings;
  const double r = options.radius;
  TriangleMesh mesh;
  mesh.vertices.reserve(static_cast<size_t>(segs) * rings + 2);
  mesh.vertices.push_back(options.center + Vec3(0.0, 0.0, r));
  for (int ring = 1; ring <= rings; ++ring) {
    const double polar = kPi * ring / (rings + 1);
    const double sp = std::sin(polar), cp = std::cos(polar);
    for (int k = 0; k < segs; ++k) {
      const double az = 2.0 * kPi * k / segs;
      mesh.vertices.push_back(
          options.center + r * Vec3(sp * std::cos(az), sp * std::sin(az), cp));
    }
  }
  mesh.vertices.push_back(options.center - Vec3(0.0, 0.0, r));
  const int32_t north = 0;
  const int32_t south = mesh.num_vertices() - 1;
  auto ring_vertex = [&](int ring, int k) {
    return static_cast<int32_t>(1 + (ring - 1) * segs + (k % segs));
  };
  mesh.triangles.reserve(2 * static_cast<size_t>(segs) * rings);
  for (int k = 0; k < segs; ++k) {
    mesh.triangles.push_back({north, ring_vertex(1, k), ring_vertex(1, k + 1)});
  }
  for (int ring = 1; ring < rings; ++ring) {
    for (int k = 0; k < segs; ++k) {
      const int32_t u0 = ring_vertex(ring, k), u1 = ring_vertex(ring, k + 1);
      const int32_t l0 = ring_vertex(ring + 1, k),
                    l1 = ring_vertex(ring + 1, k + 1);
      mesh.triangles.push_back({u0, l0, l1});
      mesh.triangles.push_back({u0, l1, u1});
    }
  }
  for (int k = 0; k < segs; ++k) {
    mesh.triangles.push_back(
        {south, ring_vertex(rings, k + 1), ring_vertex(rings, k)});
  }
  return mesh;
}

// ----------------------------------------------------------------- cubes --

bool RandomCubesOptions::IsValid(std::string* error) const {
  std::ostringstream msg;
  msg << "RandomCubesOptions.";
  if (count < 1 || count > 1000000) {
    msg << "count = " << count << ": accepted 1..1000000";
    return Fail(error, msg.str());
  }
  if (!std::isfinite(edge) || !(edge > 0.0)) {
    msg << "edge = " << edge << ": must be finite and > 0 [m]";
    return Fail(error, msg.str());
  }
  if (!IsFinite(region.min) || !IsFinite(region.max) || region.IsEmpty()) {
    msg << "region = [(" << region.min.transpose() << "), ("
        << region.max.transpose()
        << ")]: must be finite with min <= max on every axis [m]";
    return Fail(error, msg.str());
  }
  if (!std::isfinite(min_gap) || min_gap < 0.0) {
    msg << "min_gap = " << min_gap << ": must be finite and >= 0 [m]";
    return Fail(error, msg.str());
  }
  if (max_tries < 1) {
    msg << "max_tries = " << max_tries << ": must be >= 1";
    return Fail(error, msg.str());
  }
  return true;
}

TriangleMesh MakeRandomCubes(const RandomCubesOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(error);
  std::mt19937_64 engine(options.seed);
  // 53 random bits -> [0, 1): exact, and the same on every standard library.
  auto uniform = [&engine]() {
    return static_cast<double>(engine() >> 11) * 0x1.0p-53;
  };
  const Vec3 lo = options.region.min;
  const Vec3 extent = options.region.max - options.region.min;
  const double edge = options.edge;

  std::vector<Vec3> centres;
  centres.reserve(options.count);
  int tries = 0;
  while (static_cast<int>(centres.size()) < options.count) {
    if (tries >= options.max_tries) {
      std::ostringstream msg;
      msg << "MakeRandomCubes: placed " << centres.size() << " of "
          << options.count << " cubes (edge " << edge << " m, min_gap "
          << options.min_gap
          << " m) in RandomCubesOptions.max_tries = " << options.max_tries
          << " draws; enlarge the region, raise max_tries, or lower count, "
             "edge or min_gap";
      throw InputError(msg.str());
    }
    ++tries;
    Vec3 c;
    c.x() = lo.x() + uniform() * extent.x();
    c.y() = lo.y() + uniform() * extent.y();
    c.z() = lo.z() + uniform() * extent.z();
    bool accepted = true;
    for (const Vec3& other : centres) {
      // Euclidean distance between two axis-aligned cubes of edge `edge`.
      double gap2 = 0.0;
      for (int axis = 0; axis < 3; ++axis) {
        const double g = std::abs(c[axis] - other[axis]) - edge;
        if (g > 0.0) gap2 += g * g;
      }
      const double gap = std::sqrt(gap2);
      if (!(gap > 0.0) || gap < options.min_gap) {
        accepted = false;
        break;
      }
    }
    if (accepted) centres.push_back(c);
  }

  TriangleMesh mesh;
  mesh.vertices.reserve(14 * centres.size());
  mesh.triangles.reserve(24 * centres.size());
  const double h = 0.5 * edge;
  for (const Vec3& c : centres) {
    const int32_t base = mesh.num_vertices();
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 sign((corner & 1) ? 1.0 : -1.0, (corner & 2) ? 1.0 : -1.0,
                      (corner & 4) ? 1.0 : -1.0);
      mesh.vertices.push_back(c + h * sign);
    }
    for (int axis = 0; axis < 3; ++axis) {
      for (int side = 0; side < 2; ++side) {
        Vec3 offset = Vec3::Zero();
        offset[axis] = side == 0 ? -h : h;
        mesh.vertices.push_back(c + offset);
      }
    }
    for (int axis = 0; axis < 3; ++axis) {
      for (int side = 0; side < 2; ++side) {
        const int sign = side == 0 ? -1 : 1;
        // (t1, t2, normal) right-handed, so corners listed by (s1, s2) =
        // (-,-), (+,-), (+,+), (-,+) go CCW around the outward normal.
        int t1 = (axis + 1) % 3, t2 = (axis + 2) % 3;
        if (sign < 0) std::swap(t1, t2);
        const int s1[4] = {-1, 1, 1, -1};
        const int s2[4] = {-1, -1, 1, 1};
        int32_t ring[4];
        for (int q = 0; q < 4; ++q) {
          int bits = 0;
          if (sign > 0) bits |= 1 << axis;
          if (s1[q] > 0) bits |= 1 << t1;
          if (s2[q] > 0) bits |= 1 << t2;
          ring[q] = base + bits;
        }
        const int32_t centre = base + 8 + 2 * axis + side;
        for (int q = 0; q < 4; ++q) {
          mesh.triangles.push_back({centre, ring[q], ring[(q + 1) % 4]});
        }
      }
    }
  }
  return mesh;
}

// ----------------------------------------------------------------- tubes --

double InterwovenTubesClearance(const InterwovenTubesOptions& options) {
  std::string error;
  if (!TubeShapeIsValid(options, &error)) throw InputError(error);
  const WeaveShape shape = ShapeOf(options);
  const std::vector<Vec3> tube0 = CentrePolyline(shape, options.along);
  double best = std::numeric_limits<double>::infinity();
  // Tube j turned by -2 pi i / (tubes m) is tube j - i: every pair's distance
  // is a (0, k) distance.
  std::vector<Vec3> other(tube0.size());
  for (int k = 1; k < options.tubes; ++k) {
    const Eigen::Matrix3d rot = TubeRotation(k, options.tubes, options.waves);
    for (size_t v = 0; v < tube0.size(); ++v) other[v] = rot * tube0[v];
    best = std::min(best, PolylineDistance(tube0, other));
  }
  return best * options.scale;
}

bool InterwovenTubesOptions::IsValid(std::string* error) const {
  if (!TubeShapeIsValid(*this, error)) return false;
  std::ostringstream msg;
  msg << "InterwovenTubesOptions.";
  if (around < 3) {
    msg << "around = " << around << ": must be >= 3";
    return Fail(error, msg.str());
  }
  if (2 * static_cast<int64_t>(around) * along * tubes > kMaxTriangles) {
    msg << "around = " << around << ", along = " << along
        << ", tubes = " << tubes
        << ": 2 * around * along * tubes triangles must fit in int32";
    return Fail(error, msg.str());
  }
  if (!std::isfinite(tube_radius) || !(tube_radius > 0.0)) {
    msg << "tube_radius = " << tube_radius << ": must be finite and > 0 [m]";
    return Fail(error, msg.str());
  }
  // Tubes are disjoint when their centre polylines are more than two radii
  // apart (each tube's mesh lies within one radius of its polyline). A tube's
  // successive turns around the weave's core have the other tubes between
  // them, so away from a bend it stays farther from itself than from them;
  // the bend is checked against the centre line's radius of curvature.
  const double clearance = InterwovenTubesClearance(*this) / scale;
  if (!(tube_radius < 0.5 * clearance)) {
    msg << "tube_radius = " << tube_radius
        << " m: tubes would touch, their centre lines come within " << clearance
        << " m of each other (tubes = " << tubes << ", size = " << size
        << " m, along = " << along << ", waves = " << waves
        << "); accepted: 0 < tube_radius < " << 0.5 * clearance << " m";
    return Fail(error, msg.str());
  }
  const double bend = MinCurvatureRadius(ShapeOf(*this), along);
  if (!(tube_radius < bend)) {
    msg << "tube_radius = " << tube_radius
        << " m: a tube would fold into itself where its centre line bends "
           "with radius "
        << bend << " m; accepted: 0 < tube_radius < " << bend << " m";
    return Fail(error, msg.str());
  }
  return true;
}

TriangleMesh MakeInterwovenTubes(const InterwovenTubesOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(error);
  const WeaveShape shape = ShapeOf(options);
  const int along = options.along;
  const int around = options.around;
  const double r = options.tube_radius;

  // Tube 0: a ring in the normal plane at each theta_k, framed by the plan-
  // radial direction (never parallel to the tangent, whose tangential plan
  // component is rho > 0), so the frame is periodic and the tube closes.
  std::vector<Vec3> tube0;
  tube0.reserve(static_cast<size_t>(along) * around);
  for (int k = 0; k < along; ++k) {
    const double theta = Theta(k, along);
    Vec3 c, d1;
    CentreLine(shape, theta, &c, &d1, nullptr);
    const Vec3 tangent = d1.normalized();
    const Vec3 radial(std::cos(theta), std::sin(theta), 0.0);
    const Vec3 normal = (radial - radial.dot(tangent) * tangent).normalized();
    const Vec3 binormal = tangent.cross(normal);
    for (int l = 0; l < around; ++l) {
      const double beta = 2.0 * kPi * l / around;
      tube0.push_back(
          c + r * (std::cos(beta) * normal + std::sin(beta) * binormal));
    }
  }

  TriangleMesh mesh;
  mesh.vertices.reserve(tube0.size() * options.tubes);
  mesh.triangles.reserve(2 * tube0.size() * options.tubes);
  for (int t = 0; t < options.tubes; ++t) {
    const Eigen::Matrix3d rot = TubeRotation(t, options.tubes, options.waves);
    const int32_t base = mesh.num_vertices();
    for (const Vec3& p : tube0) {
      mesh.vertices.push_back(options.scale * (t == 0 ? p : Vec3(rot * p)));
    }
    auto v = [&](int k, int l) {
      return static_cast<int32_t>(base + (k % along) * around + (l % around));
    };
    // With d = cos(beta) normal + sin(beta) binormal the outward direction,
    // d/dbeta x tangent = d: going around the ring first, then along the
    // tube, winds CCW seen from outside.
    for (int k = 0; k < along; ++k) {
      for (int l = 0; l < around; ++l) {
        mesh.triangles.push_back({v(k, l), v(k, l + 1), v(k + 1, l + 1)});
        mesh.triangles.push_back({v(k, l), v(k + 1, l + 1), v(k + 1, l)});
      }
    }
  }
  return mesh;
}

}  // namespace coverwalk
