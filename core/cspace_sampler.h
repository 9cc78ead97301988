// Scrambled Sobol samples over the C-space box (x, y, z, pitch).
//
// Boost.Random's 4-dimensional Sobol sequence (64-bit, which already skips
// the all-zero first point), randomised by a digital shift: each
// coordinate's 64-bit integer is XORed with a per-dimension word drawn from
// a SplitMix64 stream of the seed. That keeps the (t, m, 4)-net structure and
// makes every seed a different, equally uniform point set. A pure function
// of the seed: reproducible on any machine.
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "core/vehicle_model.h"

namespace coverwalk {

class CspaceSampler {
 public:
  CspaceSampler(const CspaceBox& cspace, uint64_t seed);
  ~CspaceSampler();
  CspaceSampler(const CspaceSampler&) = delete;
  CspaceSampler& operator=(const CspaceSampler&) = delete;

  // The next configuration; position and pitch uniform over the box.
  Configuration Next();
  // The next point in [0, 1)^4 (before mapping to the box).
  std::array<double, 4> NextUnit();
  int64_t drawn() const { return drawn_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  CspaceBox cspace_;
  std::array<uint64_t, 4> shift_{};
  int64_t drawn_ = 0;
};

// SplitMix64: a tiny, fully specified 64-bit mixer used wherever a seed
// must become a stream of numbers identically on every platform.
uint64_t SplitMix64(uint64_t* state);
// A double in [0, 1) from the top 53 bits of SplitMix64.
double UnitFromSplitMix64(uint64_t* state);

}  // namespace coverwalk
