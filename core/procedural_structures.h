// Procedural structures: closed, exact stand-ins for the paper's test cases,
// so coverwalk runs with nothing outside the repository.
#pragma once

#include <cstdint>
#include <string>

#include "core/triangle_mesh.h"

namespace coverwalk {

// The paper's sphere: a UV sphere with `segments` around, `rings` latitude
// rings and two poles. Defaults give 24 * 20 + 2 = 482 vertices and
// 2 * 24 * 20 = 960 triangles.
//
// Layout: vertex 0 is the north pole (center + radius * z); ring r = 1..rings
// at polar angle pi * r / (rings + 1) holds vertices 1 + (r - 1) * segments +
// k at azimuth 2 pi k / segments; the south pole is the last vertex. Every
// vertex is exactly `radius` from `center` (up to rounding). Triangles: the
// north cap fan, the bands (two triangles per quad), the south cap fan; CCW
// seen from outside. Closed and manifold.
struct UvSphereOptions {
  double radius = 5.0;         // m
  int segments = 24;           // >= 3
  int rings = 20;              // latitude rings strictly between the poles, >= 1
  Vec3 center = Vec3::Zero();  // m

  bool IsValid(std::string* error) const;
};
TriangleMesh MakeUvSphere(const UvSphereOptions& options);

// The closed axis-aligned box `box`: 8 vertices, 12 triangles wound
// outwards, each face split along the diagonal from its corner with the
// smallest coordinates. Throws InputError for an empty or flat box.
TriangleMesh MakeBox(const Aabb& box);

// Randomly placed, axis-aligned cubes that neither touch nor overlap. Each
// face has its four corners and its centre: 5 nodes and 4 triangles a face,
// 14 vertices and 24 triangles a cube (corners shared between faces).
//
// Placement: a std::mt19937_64 seeded with `seed`; each raw 64-bit draw w maps
// to u = (w >> 11) * 2^-53 in [0, 1) (no std distribution, whose output is
// implementation-defined), and a candidate centre takes three draws (x, y, z):
// region.min + u * (region.max - region.min). A candidate is rejected when its
// box comes closer than `min_gap` to an accepted cube's box (Euclidean
// distance between the boxes), or touches it. The mesh is therefore the same
// on every platform for a given seed. Throws InputError when `count` cubes
// are not placed within `max_tries` candidate draws in total.
//
// Layout: cube c owns vertices 14 c .. 14 c + 13 (8 corners, corner
// (sx, sy, sz) in {0,1}^3 at index sx + 2 sy + 4 sz, then the face centres of
// -x, +x, -y, +y, -z, +z) and triangles 24 c .. 24 c + 23 (a fan of 4 around
// each face centre, CCW seen from outside). Each cube is closed.
struct RandomCubesOptions {
  int count = 6;                  // >= 1
  double edge = 1.0;              // m
  // Cube centres are drawn uniformly in this box [m].
  Aabb region = Aabb(Vec3(-5, -5, -5), Vec3(5, 5, 5));
  double min_gap = 1.0;           // m between any two cubes' surfaces (>= 0)
  uint64_t seed = 1;              // placement is a function of the seed
                                  // only (an experiment config's cubes part
                                  // defaults it to the run's seed:
                                  // experiments/experiment_config.h)
  int max_tries = 10000;          // draws before giving up (InputError)

  bool IsValid(std::string* error) const;
};
TriangleMesh MakeRandomCubes(const RandomCubesOptions& options);

// Interwoven tubes: closed tubes (tori swept along woven centre lines) that
// pass over and under each other like a basket weave, without touching.
//
// Centre lines (before `scale`): with half = size / 2, a = half / 4,
// b = 1.5 a, R0 = half - a and m = waves, tube i (i = 0..tubes-1) is
//   psi = m theta - 2 pi i / tubes,   rho = R0 + a cos(psi),
//   c_i(theta) = (rho cos(theta), rho sin(theta), b sin(psi)),  theta in
//   [0, 2 pi):
// a wavy loop around the z axis (plan radius between R0 - a and R0 + a, so the
// centre lines fit in a disc of diameter `size`) with a sinusoidal vertical
// offset. Any two tubes cross 2 m times in plan view, passing alternately
// over and under each other (at a crossing their heights are opposite).
// Tube 0 is a ring of `around` vertices in the plane normal to c_0 at each
// theta_k = 2 pi k / along, k = 0..along-1, oriented by the plan-radial
// direction, joined into 2 * around * along triangles: closed (torus
// topology), CCW seen from outside. Tube i is tube 0 turned by
// 2 pi i / (tubes m) about z (which maps c_0 onto c_i). Defaults: 4 tubes
// of 8 x 40 quads, 1280 vertices and 2560 triangles (the paper's tubes: 2562
// triangles, 1280 nodes).
//
// Layout: vertex (t * along + k) * around + l is point l of ring k of tube t;
// tube t owns triangles 2 * around * along * t onwards.
//
// Every point of a tube's mesh lies within tube_radius * scale of its centre
// polyline (its ring centres joined in order), so two tubes
// cannot touch while their centre polylines stay more than
// 2 * tube_radius * scale apart; IsValid requires exactly that (see
// InterwovenTubesClearance) and that tube_radius stays below the centre
// line's smallest radius of curvature.
struct InterwovenTubesOptions {
  int tubes = 4;            // >= 2
  double size = 10.0;       // m, overall extent of the weave (centre lines in
                            // a disc of this diameter), > 0
  double tube_radius = 0.5; // m, > 0 and < half the clearance between tubes
  int around = 8;           // segments around each tube, >= 3
  int along = 40;           // segments along each tube, >= 8 and >= 4 waves
  int waves = 2;            // over-under waves per loop, >= 1: each pair of
                            // tubes crosses 2 * waves times
  double scale = 1.0;       // multiplies every coordinate, > 0

  bool IsValid(std::string* error) const;
};
TriangleMesh MakeInterwovenTubes(const InterwovenTubesOptions& options);

// Smallest distance between the centre polylines of two different tubes
// [m, after `scale`]: the weave's clearance. Depends on tubes, size, along,
// waves and scale only; throws InputError when one of those is outside the
// range IsValid accepts.
double InterwovenTubesClearance(const InterwovenTubesOptions& options);

}  // namespace coverwalk
