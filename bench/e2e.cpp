// End-to-end benchmark: renders a scene with an integrator and prints one JSON object.
//   plc_e2e [scene.json] [passes] [width]
#include <fmt/core.h>

#include <chrono>
#include <string>

#include "accel/tracer.h"
#include "render/film.h"
#include "render/path_renderer.h"
#include "render/progressive.h"
#include "scene/scene_loader.h"

int main(int argc, char** argv) {
  using namespace plc;
  std::string path = argc > 1 ? argv[1] : std::string(PLC_SOURCE_DIR) + "/scenes/blinds/blinds.json";
  int passes = argc > 2 ? std::stoi(argv[2]) : 8;
  int width = argc > 3 ? std::stoi(argv[3]) : 256;
  try {
    Scene scene = loadScene(path).scene;
    scene.camera.height = int(double(width) * scene.camera.height / scene.camera.width);
    scene.camera.width = width;
    auto t0 = std::chrono::steady_clock::now();
    Tracer tracer(scene);
    double buildSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    PathRenderer renderer(scene, tracer, PathSettings{}, 1, 0);
    Film film(scene.camera.width, scene.camera.height);
    StopCondition stop;
    stop.passes = passes;
    ProgressiveResult r = renderProgressive(renderer, film, stop);
    fmt::print(
        "{{\"scene\": \"{}\", \"integrator\": \"path\", \"width\": {}, \"height\": {}, \"passes\": {}, \"spp\": {}, "
        "\"bvh_build_seconds\": {:.4f}, \"render_seconds\": {:.4f}, \"rays\": {}, \"mrays_per_second\": {:.3f}}}\n",
        path, scene.camera.width, scene.camera.height, r.passes, r.passes, buildSeconds, r.seconds, r.rays,
        double(r.rays) / r.seconds * 1e-6);
  } catch (const std::exception& e) {
    fmt::print(stderr, "plc_e2e: error: {}\n", e.what());
    return 2;
  }
  return 0;
}
