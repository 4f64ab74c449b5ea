#include "render/path_renderer.h"

#include "render/parallel.h"

namespace plc {

PassResult PathRenderer::renderPass(int index) {
  const Camera& cam = m_scene.camera;
  PassResult out;
  out.image = Image(cam.width, cam.height);
  PixelCount count = parallelForPixels(cam.width, cam.height, [&](int x, int y) {
    uint64_t rays = 0, nonFinite = 0;
    RGB sum{};
    uint64_t pixel = uint64_t(y) * uint64_t(cam.width) + uint64_t(x);
    for (int s = 0; s < m_spp; ++s) {
      Pcg32 rng = makeRng(m_seed, uint64_t(index), pixel, uint64_t(s));
      Ray ray = cam.jitteredRay(x, y, rng);
      RGB L = pathRadiance(m_scene, m_tracer, m_settings, ray, rng, rays);
      // A NaN or infinite sample never enters the film; it is counted instead.
      if (isFinite(L))
        sum += L;
      else
        ++nonFinite;
    }
    out.image.at(x, y) = sum / float(m_spp);
    return PixelCount{rays, nonFinite};
  });
  out.rays = count.rays;
  out.nonFinite = count.nonFinite;
  return out;
}

}  // namespace plc
