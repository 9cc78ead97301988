#include "core/cspace_sampler.h"

#include <boost/random/sobol.hpp>

namespace coverwalk {

uint64_t SplitMix64(uint64_t* state) {
  uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double UnitFromSplitMix64(uint64_t* state) {
  return static_cast<double>(SplitMix64(state) >> 11) * 0x1.0p-53;
}

struct CspaceSampler::Impl {
  boost::random::sobol engine{4};
};

CspaceSampler::CspaceSampler(const CspaceBox& cspace, uint64_t seed)
    : impl_(std::make_unique<Impl>()), cspace_(cspace) {
  uint64_t state = seed ^ 0x50b01c0ffee5eedULL;
  for (uint64_t& word : shift_) word = SplitMix64(&state);
}

CspaceSampler::~CspaceSampler() = default;

std::array<double, 4> CspaceSampler::NextUnit() {
  std::array<double, 4> u;
  for (int d = 0; d < 4; ++d) {
    const uint64_t x = static_cast<uint64_t>(impl_->engine()) ^ shift_[d];
    // Top 53 bits, centred in their cell: never exactly 0 or 1.
    u[d] = (static_cast<double>(x >> 11) + 0.5) * 0x1.0p-53;
  }
  ++drawn_;
  return u;
}

Configuration CspaceSampler::Next() {
  const std::array<double, 4> u = NextUnit();
  const Vec3 size = cspace_.box.Size();
  Configuration q;
  q.position = cspace_.box.min +
               Vec3(u[0] * size.x(), u[1] * size.y(), u[2] * size.z());
  q.pitch = cspace_.min_pitch + u[3] * (cspace_.max_pitch - cspace_.min_pitch);
  return q;
}

}  // namespace coverwalk
