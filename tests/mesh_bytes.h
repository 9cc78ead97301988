// Mesh files as bytes, for tests and fuzz seeds that need a format the
// project does not write itself.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/triangle_mesh.h"

namespace coverwalk::test {

// Binary STL: an 80-byte header (`header`, space-padded), the uint32
// triangle count `declared_count` (which may lie, for truncation tests),
// then per facet its normal, three corners (float32 each) and a uint16
// attribute; little endian (x86).
inline std::string BinaryStl(const TriangleMesh& mesh, uint32_t declared_count,
                             std::string_view header = {}) {
  std::string bytes(80, ' ');
  // (copy, not memcpy: an empty string_view's data() may be null)
  std::copy_n(header.begin(), std::min<size_t>(header.size(), 80),
              bytes.begin());
  const auto put = [&](const void* data, size_t size) {
    bytes.append(static_cast<const char*>(data), size);
  };
  put(&declared_count, 4);
  for (int32_t t = 0; t < mesh.num_triangles(); ++t) {
    const Vec3 n = mesh.TriangleNormal(t);
    const float normal[3] = {static_cast<float>(n.x()),
                             static_cast<float>(n.y()),
                             static_cast<float>(n.z())};
    put(normal, sizeof(normal));
    for (int corner = 0; corner < 3; ++corner) {
      const Vec3& p = mesh.Corner(t, corner);
      const float xyz[3] = {static_cast<float>(p.x()),
                            static_cast<float>(p.y()),
                            static_cast<float>(p.z())};
      put(xyz, sizeof(xyz));
    }
    const uint16_t attribute = 0;
    put(&attribute, 2);
  }
  return bytes;
}

}  // namespace coverwalk::test
