// Embree 3 backend of Tracer.
#include <embree3/rtcore.h>

#include <algorithm>
#include <cstring>
#include <string>

#include "accel/tracer.h"
#include "accel/ray_recorder.h"
#include "core/error.h"
#include "scene/scene.h"

namespace plc {

struct Tracer::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
};

namespace {

// A hash of the ray and the triangle to [0, 1): the same ray meets the same masked point
// the same way every time (images repeat bit for bit, for any thread count), while
// different rays see the opacity as a probability.
float maskNumber(const float* v, int n, unsigned prim) {
  uint64_t h = 0x9e3779b97f4a7c15ull ^ prim;
  for (int i = 0; i < n; ++i) {
    uint32_t bits;
    std::memcpy(&bits, &v[i], 4);
    h ^= bits;
    h *= 0xff51afd7ed558ccdull;
    h ^= h >> 33;
  }
  h *= 0xc4ceb9fe1a85ec53ull;
  h ^= h >> 33;
  return float(h >> 40) * 0x1p-24f;
}

// Opacity masks (Material::opacity): a hit on a masked triangle stands with the
// probability of its opacity there, for closest-hit and occlusion rays alike.
void maskFilter(const RTCFilterFunctionNArguments* args) {
  const Scene& scene = *static_cast<const Scene*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    unsigned prim = RTCHitN_primID(args->hit, args->N, i);
    if (!scene.material(prim).masked()) continue;
    float a = scene.opacity(prim, RTCHitN_u(args->hit, args->N, i), RTCHitN_v(args->hit, args->N, i));
    if (a >= 1.f) continue;
    float ray[6] = {RTCRayN_org_x(args->ray, args->N, i), RTCRayN_org_y(args->ray, args->N, i),
                    RTCRayN_org_z(args->ray, args->N, i), RTCRayN_dir_x(args->ray, args->N, i),
                    RTCRayN_dir_y(args->ray, args->N, i), RTCRayN_dir_z(args->ray, args->N, i)};
    if (!(maskNumber(ray, 6, prim) < a)) args->valid[i] = 0;
  }
}

}  // namespace

Tracer::Tracer(const Scene& scene) : m_impl(std::make_unique<Impl>()) {
  m_impl->device = rtcNewDevice(nullptr);
  if (!m_impl->device) throw Error("embree: cannot create device (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
  m_impl->scene = rtcNewScene(m_impl->device);
  rtcSetSceneFlags(m_impl->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(m_impl->scene, RTC_BUILD_QUALITY_HIGH);

  RTCGeometry geom = rtcNewGeometry(m_impl->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  // Embree reads vertex buffers with 16-byte loads: its own buffers carry that padding.
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), scene.positions.size()));
  for (size_t i = 0; i < scene.positions.size(); ++i) {
    v[3 * i] = scene.positions[i].x;
    v[3 * i + 1] = scene.positions[i].y;
    v[3 * i + 2] = scene.positions[i].z;
  }
  auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(uint32_t), scene.triangleCount()));
  std::copy(scene.indices.begin(), scene.indices.end(), idx);
  if (scene.hasMasks()) {
    rtcSetGeometryUserData(geom, const_cast<Scene*>(&scene));
    rtcSetGeometryIntersectFilterFunction(geom, maskFilter);
    rtcSetGeometryOccludedFilterFunction(geom, maskFilter);
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(m_impl->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(m_impl->scene);
  RTCError e = rtcGetDeviceError(m_impl->device);
  if (e != RTC_ERROR_NONE) throw Error("embree: scene build failed (error " + std::to_string(int(e)) + ")");
}

Tracer::~Tracer() {
  if (m_impl->scene) rtcReleaseScene(m_impl->scene);
  if (m_impl->device) rtcReleaseDevice(m_impl->device);
}

bool Tracer::intersect(const Ray& ray, Hit& hit) const {
  if (m_recorder) m_recorder->add(ray, false);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = ray.o.x;
  rh.ray.org_y = ray.o.y;
  rh.ray.org_z = ray.o.z;
  rh.ray.dir_x = ray.d.x;
  rh.ray.dir_y = ray.d.y;
  rh.ray.dir_z = ray.d.z;
  rh.ray.tnear = 0.f;
  rh.ray.tfar = ray.tmax;
  rh.ray.mask = 0xffffffffu;
  rh.ray.flags = 0;
  rh.ray.time = 0.f;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(m_impl->scene, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  hit.t = rh.ray.tfar;
  hit.prim = rh.hit.primID;
  hit.b1 = rh.hit.u;
  hit.b2 = rh.hit.v;
  return true;
}

bool Tracer::occluded(const Ray& ray) const {
  if (m_recorder) m_recorder->add(ray, true);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r;
  r.org_x = ray.o.x;
  r.org_y = ray.o.y;
  r.org_z = ray.o.z;
  r.dir_x = ray.d.x;
  r.dir_y = ray.d.y;
  r.dir_z = ray.d.z;
  r.tnear = 0.f;
  r.tfar = ray.tmax;
  r.mask = 0xffffffffu;
  r.flags = 0;
  r.time = 0.f;
  rtcOccluded1(m_impl->scene, &ctx, &r);
  return r.tfar < 0.f;  // Embree sets tfar to -inf on a hit
}

void Tracer::occluded(const Ray* rays, int count, bool* blocked) const {
  if (count > kPacketSize) {  // more than one packet
    for (int i = 0; i < count; i += kPacketSize) occluded(rays + i, std::min(kPacketSize, count - i), blocked + i);
    return;
  }
  if (count <= 2) {  // a packet's traversal costs about what 8 single rays do: not for one or two
    for (int i = 0; i < count; ++i) blocked[i] = occluded(rays[i]);
    return;
  }
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  alignas(32) RTCRay8 p;
  alignas(32) int valid[kPacketSize];
  for (int i = 0; i < kPacketSize; ++i) {
    const Ray& r = rays[i < count ? i : 0];
    if (i < count && m_recorder) m_recorder->add(r, true);
    valid[i] = i < count ? -1 : 0;
    p.org_x[i] = r.o.x;
    p.org_y[i] = r.o.y;
    p.org_z[i] = r.o.z;
    p.dir_x[i] = r.d.x;
    p.dir_y[i] = r.d.y;
    p.dir_z[i] = r.d.z;
    p.tnear[i] = 0.f;
    p.tfar[i] = r.tmax;
    p.time[i] = 0.f;
    p.mask[i] = 0xffffffffu;
    p.id[i] = unsigned(i);
    p.flags[i] = 0u;
  }
  rtcOccluded8(valid, m_impl->scene, &ctx, &p);
  for (int i = 0; i < count; ++i) blocked[i] = p.tfar[i] < 0.f;
}

}  // namespace plc
