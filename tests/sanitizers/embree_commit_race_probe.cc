// Builds and releases Embree scenes as core/ray_caster.cc does (the default
// device, robust high-quality scenes of one triangle geometry, here a grid
// of squares), on the main thread with no coverwalk code in the process: a
// race ThreadSanitizer reports here is between Embree's own calls. Whether a
// TBB worker takes part in one build depends on scheduling, so it builds
// up to kScenes of them. Exits 0 when Embree reports no error. Run by
// sanitizer_suppressions_test.
#include <embree3/rtcore.h>

#include <cstdio>

namespace {

constexpr int kScenes = 50;
constexpr unsigned kGrid = 64;  // kGrid x kGrid squares, two triangles each

bool BuildAndReleaseOneScene(RTCDevice device) {
  RTCScene scene = rtcNewScene(device);
  rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
  const unsigned side = kGrid + 1;
  auto* vertices = static_cast<float*>(
      rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                              3 * sizeof(float), side * side));
  auto* indices = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(unsigned), 2 * kGrid * kGrid));
  if (vertices == nullptr || indices == nullptr) {
    std::fprintf(stderr, "rtcSetNewGeometryBuffer failed\n");
    rtcReleaseGeometry(geometry);
    rtcReleaseScene(scene);
    return false;
  }
  for (unsigned i = 0; i < side; ++i) {
    for (unsigned j = 0; j < side; ++j) {
      float* v = vertices + 3 * (i * side + j);
      v[0] = static_cast<float>(i);
      v[1] = static_cast<float>(j);
      v[2] = static_cast<float>((i * 7 + j * 3) % 5);
    }
  }
  for (unsigned i = 0; i < kGrid; ++i) {
    for (unsigned j = 0; j < kGrid; ++j) {
      const unsigned a = i * side + j, b = a + side, c = b + 1, d = a + 1;
      unsigned* t = indices + 6 * (i * kGrid + j);
      t[0] = a; t[1] = b; t[2] = c;
      t[3] = a; t[4] = c; t[5] = d;
    }
  }
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene);
  const bool ok = rtcGetDeviceError(device) == RTC_ERROR_NONE;
  rtcReleaseScene(scene);
  return ok;
}

}  // namespace

int main() {
  RTCDevice device = rtcNewDevice(nullptr);
  if (device == nullptr) {
    std::fprintf(stderr, "rtcNewDevice failed\n");
    return 1;
  }
  bool ok = true;
  for (int k = 0; k < kScenes && ok; ++k) ok = BuildAndReleaseOneScene(device);
  rtcReleaseDevice(device);
  std::printf("embree: %s\n", ok ? "committed" : "error");
  std::fflush(stdout);
  return ok ? 0 : 1;
}
