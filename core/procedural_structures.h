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
struct UvSphereOptions {
  double radius = 5.0;         // m
  int segments = 24;           // >= 3
  int rings = 20;              // latitude rings strictly between the poles, >= 1
  Vec3 center = Vec3::Zero();  // m

  bool IsValid(std::string* error) const;
};
TriangleMesh MakeUvSphere(const UvSphereOptions& options);

// Randomly placed, axis-aligned cubes that neither touch nor overlap. Each
// face has its four corners and its centre: 5 nodes and 4 triangles a face,
// 14 vertices and 24 triangles a cube (corners shared between faces).
struct RandomCubesOptions {
  int count = 6;                  // >= 1
  double edge = 1.0;              // m
  // Cube centres are drawn uniformly in this box [m].
  Aabb region = Aabb(Vec3(-5, -5, -5), Vec3(5, 5, 5));
  double min_gap = 1.0;           // m between any two cubes' surfaces (>= 0)
  uint64_t seed = 1;              // placement is a function of the seed only
  int max_tries = 10000;          // draws before giving up (InputError)

  bool IsValid(std::string* error) const;
};
TriangleMesh MakeRandomCubes(const RandomCubesOptions& options);

// Interwoven tubes: closed tubes (tori swept along woven centre lines) that
// pass over and under each other like a basket weave, without touching.
struct InterwovenTubesOptions {
  int tubes = 4;            // >= 2
  double size = 10.0;       // m, overall extent of the weave
  double tube_radius = 0.5; // m
  int around = 12;          // segments around each tube, >= 3
  int along = 64;           // segments along each tube, >= 8
  double scale = 1.0;       // multiplies every coordinate

  bool IsValid(std::string* error) const;
};
TriangleMesh MakeInterwovenTubes(const InterwovenTubesOptions& options);

}  // namespace coverwalk
