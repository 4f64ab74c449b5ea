#pragma once
// The ray-tracing interface: closest hit and occlusion. Embree 3 on the CPU; a CUDA
// backend will implement the same two calls.
#include <memory>

#include "accel/ray.h"

namespace plc {

struct Scene;
class RayRecorder;

class Tracer {
 public:
  // With opacity masks (Material::opacity) the tracer reads the scene's materials while
  // tracing: the scene must outlive it.
  explicit Tracer(const Scene& scene);
  ~Tracer();
  Tracer(const Tracer&) = delete;
  Tracer& operator=(const Tracer&) = delete;

  // Closest hit along the ray within (0, ray.tmax); false when nothing is hit.
  bool intersect(const Ray& ray, Hit& hit) const;
  // True when anything blocks the ray within (0, ray.tmax).
  bool occluded(const Ray& ray) const;
  // occluded() of `count` rays into blocked[], kPacketSize at a time: Embree packets (rays
  // that start near one another, as a cut's shadow rays do, traverse the tree together).
  static constexpr int kPacketSize = 8;
  void occluded(const Ray* rays, int count, bool* blocked) const;
  // Every ray traced from now on also goes to `recorder` (null: none), for measurements
  // (bench/ray_replay.cpp). Not while rays are being traced.
  void setRecorder(RayRecorder* recorder) { m_recorder = recorder; }

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
  RayRecorder* m_recorder = nullptr;
};

// A lightcut's visibility callable (lightcut.h) that traces with a Tracer: one shadow ray, or
// a batch of them in packets.
struct TracerVisibility {
  const Tracer& tracer;
  bool operator()(const Ray& r) const { return !tracer.occluded(r); }
  void operator()(const Ray* rays, int count, bool* visible) const {
    tracer.occluded(rays, count, visible);  // blocked, then turned into visible
    for (int i = 0; i < count; ++i) visible[i] = !visible[i];
  }
};

}  // namespace plc
