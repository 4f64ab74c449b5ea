#pragma once
// Every ray a Tracer traces, kept per thread in the order each thread traced them
// (Tracer::setRecorder): bench/ray_replay.cpp traces an iteration's own rays again, bare, to
// measure how much of the iteration's time its rays take.
#include <tbb/enumerable_thread_specific.h>

#include <vector>

#include "accel/ray.h"

namespace plc {

struct RecordedRay {
  Ray ray;
  bool occlusion;  // an occlusion query; else a closest hit
};

class RayRecorder {
 public:
  void add(const Ray& ray, bool occlusion) { m_rays.local().push_back(RecordedRay{ray, occlusion}); }
  // One list per thread that traced, each in its own order.
  std::vector<std::vector<RecordedRay>> take() {
    std::vector<std::vector<RecordedRay>> out;
    for (std::vector<RecordedRay>& v : m_rays)
      if (!v.empty()) out.push_back(std::move(v));
    m_rays.clear();
    return out;
  }

 private:
  tbb::enumerable_thread_specific<std::vector<RecordedRay>> m_rays;
};

}  // namespace plc
