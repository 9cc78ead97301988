#include "core/ray_caster.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

#include "core/check.h"
#include "core/errors.h"

namespace coverwalk {
namespace {

// Rays per rtcOccluded16 packet.
constexpr int kPacket = 16;

const char* EmbreeErrorName(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE:
      return "RTC_ERROR_NONE";
    case RTC_ERROR_UNKNOWN:
      return "RTC_ERROR_UNKNOWN";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "RTC_ERROR_INVALID_ARGUMENT";
    case RTC_ERROR_INVALID_OPERATION:
      return "RTC_ERROR_INVALID_OPERATION";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "RTC_ERROR_OUT_OF_MEMORY";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "RTC_ERROR_UNSUPPORTED_CPU";
    case RTC_ERROR_CANCELLED:
      return "RTC_ERROR_CANCELLED";
  }
  return "unknown RTCError";
}

}  // namespace

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  // Subtracted from every point before it is rounded to float: the centre of
  // the mesh's bounds, so float coordinates stay small (see EndTolerance).
  Vec3 shift = Vec3::Zero();
  // Ray packets (rtcOccluded4/8/16 and the streams) exist only in Embree
  // builds with EMBREE_RAY_PACKETS; Embree reports that as stream support.
  bool packets_supported = false;

  // Text of the last error Embree reported through the error callback. The
  // callback may run on any thread, hence the mutex.
  std::mutex error_mutex;
  std::string last_error_text;

  ~Impl() {
    if (scene != nullptr) rtcReleaseScene(scene);
    if (device != nullptr) rtcReleaseDevice(device);
  }

  static void OnError(void* user, RTCError code, const char* text) {
    auto* self = static_cast<Impl*>(user);
    std::lock_guard<std::mutex> lock(self->error_mutex);
    self->last_error_text = std::string(EmbreeErrorName(code)) + ": " +
                            (text != nullptr ? text : "(no message)");
  }

  // Throws when Embree has an error pending for this thread on
  // `device_or_null`.
  void Check(RTCDevice device_or_null, const char* call) {
    const RTCError code = rtcGetDeviceError(device_or_null);
    if (code == RTC_ERROR_NONE) return;
    std::string text;
    {
      std::lock_guard<std::mutex> lock(error_mutex);
      text.swap(last_error_text);
    }
    throw std::runtime_error(std::string("Embree: ") + call + " failed with " +
                             EmbreeErrorName(code) +
                             (text.empty() ? "" : " (" + text + ")"));
  }

  // Query-time check: queries are const and may run on many threads; Embree
  // keeps its error code per thread, so this reads only this thread's state.
  void CheckQuery(const char* call) const {
    const RTCError code = rtcGetDeviceError(device);
    if (code != RTC_ERROR_NONE) {
      throw std::runtime_error(std::string("Embree: ") + call +
                               " failed with " + EmbreeErrorName(code));
    }
  }

  // The Embree ray of the sight line from -> to (see RayCaster::Occluded).
  // Returns false when no ray is needed: the segment is no longer than its
  // end tolerance (nothing can lie between), which includes from == to.
  // Non-finite input is reported through `non_finite`.
  bool MakeRay(const Vec3& from, const Vec3& to, RTCRay* ray,
               bool* non_finite) const {
    const Vec3 d = to - from;
    const double length = d.norm();
    *non_finite = !std::isfinite(length) || !from.allFinite();
    if (*non_finite) return false;
    const double tfar = length - EndTolerance(length);
    if (!(tfar > 0.0)) return false;
    const Vec3 origin = from - shift;
    const Vec3 dir = d / length;
    ray->org_x = static_cast<float>(origin.x());
    ray->org_y = static_cast<float>(origin.y());
    ray->org_z = static_cast<float>(origin.z());
    ray->tnear = 0.0f;
    ray->dir_x = static_cast<float>(dir.x());
    ray->dir_y = static_cast<float>(dir.y());
    ray->dir_z = static_cast<float>(dir.z());
    ray->time = 0.0f;
    ray->tfar = static_cast<float>(tfar);
    ray->mask = std::numeric_limits<unsigned int>::max();
    ray->id = 0;
    ray->flags = 0;
    return true;
  }
};

// max(1 mm, 1e-4 * distance). Why both terms:
//  * The absolute 1 mm covers the rounding of the scene to float. After the
//    shift to the bounds' centre, coordinates below 64 m in magnitude (the
//    5-30 m structures plus standoff) move by at most half a float ulp,
//    1.9e-6 m, when rounded; a vertex and a ray origin together by about
//    4e-6 m. The stopped end lies tol * sin(g) off the plane of the target's
//    triangle (g: the grazing angle of the sight line at that triangle, or at
//    a neighbour sharing the target's edge or vertex), so a node is not
//    self-occluded for g above about 0.25 degrees at any range (about 1
//    degree for coordinates up to 256 m). Measured: with no tolerance at all,
//    nearly two thirds of the visible surface points of the 960-triangle
//    sphere occlude themselves.
//  * The relative 1e-4 covers Embree's float arithmetic in the ray's frame
//    and the rounding of the unit direction (about 6e-8 * distance off the
//    line), which grow with the length of the sight line.
// A blocker nearer to the target than the tolerance is ignored: 1 mm up to
// 10 m (the sonar's default maximum range), 1 cm at 100 m. That is far below
// a profiling sonar's resolution; a plate 1 cm in front of a node blocks any
// sight line shorter than 100 m.
double RayCaster::EndTolerance(double distance) {
  return std::max(1e-3, 1e-4 * distance);
}

RayCaster::RayCaster(const TriangleMesh& mesh)
    : impl_(std::make_unique<Impl>()) {
  if (mesh.empty()) return;  // Nothing to hit: every query is unoccluded.

  const int32_t nv = mesh.num_vertices();
  for (int32_t t = 0; t < mesh.num_triangles(); ++t) {
    for (int corner = 0; corner < 3; ++corner) {
      const int32_t v = mesh.triangles[t][corner];
      if (v < 0 || v >= nv) {
        throw InputError("RayCaster: triangle " + std::to_string(t) +
                         " has vertex index " + std::to_string(v) +
                         ", expected one in [0, " + std::to_string(nv) + ")");
      }
      if (!mesh.vertices[v].allFinite()) {
        throw InputError("RayCaster: vertex " + std::to_string(v) +
                         " of triangle " + std::to_string(t) +
                         " is not finite; expected finite coordinates [m]");
      }
    }
  }

  Impl& im = *impl_;
  im.shift = mesh.Bounds().Center();

  im.device = rtcNewDevice(nullptr);
  if (im.device == nullptr) im.Check(nullptr, "rtcNewDevice");
  rtcSetDeviceErrorFunction(im.device, &Impl::OnError, &im);
  im.Check(im.device, "rtcSetDeviceErrorFunction");

  // Both sides of every triangle must block: refuse a build with culling.
  const ssize_t culling = rtcGetDeviceProperty(
      im.device, RTC_DEVICE_PROPERTY_BACKFACE_CULLING_ENABLED);
  im.Check(im.device, "rtcGetDeviceProperty(BACKFACE_CULLING_ENABLED)");
  if (culling != 0) {
    throw std::runtime_error(
        "Embree: this build has backface culling enabled; coverwalk needs both "
        "triangle sides to block sight lines");
  }
  im.packets_supported =
      rtcGetDeviceProperty(im.device,
                           RTC_DEVICE_PROPERTY_RAY_STREAM_SUPPORTED) != 0;
  im.Check(im.device, "rtcGetDeviceProperty(RAY_STREAM_SUPPORTED)");

  im.scene = rtcNewScene(im.device);
  im.Check(im.device, "rtcNewScene");
  // Robust traversal and intersection: without it about 5% of sight lines
  // aimed exactly at shared edges and vertices of a closed mesh slip through
  // (measured: third_party_notes/embree.md); with it none did.
  rtcSetSceneFlags(im.scene, RTC_SCENE_FLAG_ROBUST);
  im.Check(im.device, "rtcSetSceneFlags");
  rtcSetSceneBuildQuality(im.scene, RTC_BUILD_QUALITY_HIGH);
  im.Check(im.device, "rtcSetSceneBuildQuality");

  RTCGeometry geometry = rtcNewGeometry(im.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  im.Check(im.device, "rtcNewGeometry");
  // Released at the end of this scope; the scene keeps its own reference
  // once attached. On a throw before that it is released here as well.
  struct GeometryRef {
    RTCGeometry g;
    ~GeometryRef() { rtcReleaseGeometry(g); }
  } geometry_ref{geometry};

  rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
  im.Check(im.device, "rtcSetGeometryBuildQuality");

  // Embree pads buffers it allocates itself, so these may be filled exactly.
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
      static_cast<size_t>(nv)));
  im.Check(im.device, "rtcSetNewGeometryBuffer(VERTEX)");
  CW_CHECK(vertices != nullptr, "Embree returned no vertex buffer");
  for (int32_t v = 0; v < nv; ++v) {
    const Vec3 p = mesh.vertices[v] - im.shift;
    vertices[3 * v + 0] = static_cast<float>(p.x());
    vertices[3 * v + 1] = static_cast<float>(p.y());
    vertices[3 * v + 2] = static_cast<float>(p.z());
  }

  const int32_t nt = mesh.num_triangles();
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
      3 * sizeof(unsigned), static_cast<size_t>(nt)));
  im.Check(im.device, "rtcSetNewGeometryBuffer(INDEX)");
  CW_CHECK(indices != nullptr, "Embree returned no index buffer");
  for (int32_t t = 0; t < nt; ++t) {
    for (int corner = 0; corner < 3; ++corner) {
      indices[3 * t + corner] =
          static_cast<unsigned>(mesh.triangles[t][corner]);
    }
  }

  rtcCommitGeometry(geometry);
  im.Check(im.device, "rtcCommitGeometry");
  rtcAttachGeometry(im.scene, geometry);
  im.Check(im.device, "rtcAttachGeometry");
  rtcCommitScene(im.scene);
  im.Check(im.device, "rtcCommitScene");
}

RayCaster::~RayCaster() = default;

std::optional<RayCaster::Hit> RayCaster::FirstHit(const Vec3& from,
                                                  const Vec3& to) const {
  const Impl& im = *impl_;
  RTCRayHit query;
  bool non_finite = false;
  if (!im.MakeRay(from, to, &query.ray, &non_finite)) return std::nullopt;
  if (im.scene == nullptr) return std::nullopt;
  query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  query.hit.primID = RTC_INVALID_GEOMETRY_ID;
  query.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcIntersect1(im.scene, &context, &query);
  im.CheckQuery("rtcIntersect1");
  if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  Hit hit;
  hit.distance = query.ray.tfar;
  hit.triangle = static_cast<int32_t>(query.hit.primID);
  return hit;
}

bool RayCaster::Occluded(const Vec3& from, const Vec3& to) const {
  const Impl& im = *impl_;
  RTCRay ray;
  bool non_finite = false;
  if (!im.MakeRay(from, to, &ray, &non_finite)) return non_finite;
  if (im.scene == nullptr) return false;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcOccluded1(im.scene, &context, &ray);
  im.CheckQuery("rtcOccluded1");
  // Embree sets tfar to -inf on a hit.
  return ray.tfar < 0.0f;
}

void RayCaster::OccludedBatch(std::span<const Vec3> from,
                              std::span<const Vec3> to,
                              std::span<uint8_t> occluded) const {
  CW_CHECK(from.size() == to.size() && from.size() == occluded.size(),
           "OccludedBatch: spans of different sizes");
  const Impl& im = *impl_;
  // Packets of 16 with valid masks, traced with the incoherent flag: in
  // robust mode these give bit-for-bit the answers of rtcOccluded1, while
  // rtcOccluded1M and coherent packets let a few rays slip through shared
  // edges and vertices (measured: third_party_notes/embree.md).
  alignas(64) RTCRay16 packet;
  alignas(64) int valid[kPacket];
  size_t slot[kPacket];  // index into the spans of each lane
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;

  size_t i = 0;
  const size_t n = from.size();
  while (i < n) {
    int lanes = 0;
    for (; i < n && lanes < kPacket; ++i) {
      RTCRay ray;
      bool non_finite = false;
      if (im.scene == nullptr ||
          !im.MakeRay(from[i], to[i], &ray, &non_finite)) {
        occluded[i] = non_finite ? 1 : 0;
        continue;
      }
      if (!im.packets_supported) {
        RTCIntersectContext single;
        rtcInitIntersectContext(&single);
        rtcOccluded1(im.scene, &single, &ray);
        im.CheckQuery("rtcOccluded1");
        occluded[i] = ray.tfar < 0.0f ? 1 : 0;
        continue;
      }
      const int k = lanes++;
      slot[k] = i;
      valid[k] = -1;
      packet.org_x[k] = ray.org_x;
      packet.org_y[k] = ray.org_y;
      packet.org_z[k] = ray.org_z;
      packet.tnear[k] = ray.tnear;
      packet.dir_x[k] = ray.dir_x;
      packet.dir_y[k] = ray.dir_y;
      packet.dir_z[k] = ray.dir_z;
      packet.time[k] = ray.time;
      packet.tfar[k] = ray.tfar;
      packet.mask[k] = ray.mask;
      packet.id[k] = ray.id;
      packet.flags[k] = ray.flags;
    }
    if (lanes == 0) continue;
    // Unused lanes get a finite, empty ray as well as a zero mask: Embree's
    // 8-wide kernels (AVX2 machines split the 16-packet) assert that every
    // lane they trace holds a valid ray, and stack garbage may be NaN.
    for (int k = lanes; k < kPacket; ++k) {
      valid[k] = 0;
      packet.org_x[k] = packet.org_y[k] = packet.org_z[k] = 0.0f;
      packet.dir_x[k] = packet.dir_y[k] = 0.0f;
      packet.dir_z[k] = 1.0f;
      packet.tnear[k] = 0.0f;
      packet.tfar[k] = 0.0f;
      packet.time[k] = 0.0f;
      packet.mask[k] = 0;
      packet.id[k] = 0;
      packet.flags[k] = 0;
    }
    rtcOccluded16(valid, im.scene, &context, &packet);
    im.CheckQuery("rtcOccluded16");
    for (int k = 0; k < lanes; ++k) {
      occluded[slot[k]] = packet.tfar[k] < 0.0f ? 1 : 0;
    }
  }
}

}  // namespace coverwalk
