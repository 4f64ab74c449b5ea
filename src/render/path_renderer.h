#pragma once
// Path-traced passes: spp jittered samples per pixel per pass, through the camera's pixel filter.
#include "accel/tracer.h"
#include "render/pass_renderer.h"
#include "render/path_integrator.h"

namespace plc {

class PathRenderer : public PassRenderer {
 public:
  PathRenderer(const Scene& scene, const Tracer& tracer, PathSettings settings, int spp, uint64_t seed)
      : m_scene(scene), m_tracer(tracer), m_settings(settings), m_spp(spp), m_seed(seed) {}
  PassResult renderPass(int index) override;
  std::string name() const override { return "path"; }

 private:
  const Scene& m_scene;
  const Tracer& m_tracer;
  PathSettings m_settings;
  int m_spp;
  uint64_t m_seed;
};

}  // namespace plc
