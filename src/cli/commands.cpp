#include "cli/commands.h"

#include <fmt/core.h>
#include <tbb/global_control.h>

#include <filesystem>
#include <memory>

#include "accel/tracer.h"
#include "core/error.h"
#include "image/image_io.h"
#include "image/metrics.h"
#include "render/path_renderer.h"
#include "render/progress.h"
#include "render/progressive.h"
#include "scene/scene_loader.h"

namespace plc::cli {
namespace fs = std::filesystem;

namespace {

void prepareOutput(const std::string& path) {
  std::string ext = lowerExtension(path);
  if (ext != ".exr" && ext != ".pfm" && ext != ".png")
    throw fileError(path, "unknown image extension '" + ext + "' (use .exr, .pfm or .png)");
  fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec) throw fileError(path, "cannot create directory '" + parent.string() + "': " + ec.message());
  }
}

}  // namespace

int runRender(const RenderOptions& opt, LoadedScene& loaded) {
  Scene& scene = loaded.scene;
  if (opt.width > 0 || opt.height > 0) {
    int w = opt.width > 0 ? opt.width : scene.camera.width;
    int h = opt.height > 0 ? opt.height : scene.camera.height;
    checkResolution(opt.scene, w, h);
    scene.camera.width = w;
    scene.camera.height = h;
  }
  std::vector<std::string> outputs = opt.outputs;
  if (outputs.empty()) {
    std::string stem = fs::path(opt.scene).stem().string();
    outputs = {"out/" + stem + ".exr", "out/" + stem + ".png"};
  }
  for (const std::string& o : outputs) prepareOutput(o);

  std::unique_ptr<tbb::global_control> threads;
  if (opt.threads > 0)
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(opt.threads));

  Tracer tracer(scene);
  std::unique_ptr<PassRenderer> renderer;
  if (opt.integrator == "path") {
    PathSettings ps;
    ps.maxDepth = opt.maxDepth;
    renderer = std::make_unique<PathRenderer>(scene, tracer, ps, opt.spp, opt.seed);
  } else {
    throw Error("unknown integrator '" + opt.integrator + "' (available: path)");
  }

  StopCondition stop;
  stop.seconds = opt.time;
  stop.passes = opt.iterations > 0 ? opt.iterations : (opt.time > 0 ? 0 : 16);
  Film film(scene.camera.width, scene.camera.height);
  ProgressReporter progress(opt.quiet);
  ProgressiveResult res = renderProgressive(*renderer, film, stop, [&](const PassEvent& ev, const Film&) { progress.update(ev); });
  progress.finish();

  Image img = film.average();
  for (const std::string& o : outputs) writeImage(o, img, opt.exposure);
  if (!opt.quiet) {
    fmt::print(stderr, "{}: {} passes x {} spp in {:.2f}s, {:.2f} Mrays/s; wrote", renderer->name(), res.passes, opt.spp,
               res.seconds, res.seconds > 0 ? double(res.rays) / res.seconds * 1e-6 : 0.0);
    for (const std::string& o : outputs) fmt::print(stderr, " {}", o);
    fmt::print(stderr, "\n");
  }
  return 0;
}

int runInfo(const std::string& path) {
  LoadedScene loaded = loadScene(path);
  const Scene& s = loaded.scene;
  RGB emitted{};
  for (int t : s.emitters) emitted += s.material(size_t(t)).ke * (s.triangleArea(size_t(t)) * kPi);
  fmt::print("scene: {}\n", path);
  fmt::print("triangles: {}\n", s.triangleCount());
  fmt::print("vertices: {}\n", s.positions.size());
  fmt::print("materials: {}\n", s.materials.size());
  fmt::print("textures: {}\n", s.textures.size());
  fmt::print("emitters: {} triangles, power {:.6g} {:.6g} {:.6g} W\n", s.emitters.size(), emitted.r, emitted.g, emitted.b);
  fmt::print("lights: {} point, {} directional, {} environment\n", s.pointLights.size(), s.directionalLights.size(),
             s.hasEnvironment ? 1 : 0);
  fmt::print("bounds: [{:.6g} {:.6g} {:.6g}] - [{:.6g} {:.6g} {:.6g}]\n", s.bounds.lo.x, s.bounds.lo.y, s.bounds.lo.z,
             s.bounds.hi.x, s.bounds.hi.y, s.bounds.hi.z);
  fmt::print("camera: {}x{}\n", s.camera.width, s.camera.height);
  return 0;
}

int runCompare(const std::string& a, const std::string& b, const std::string& diff) {
  Image ia = readImage(a), ib = readImage(b);
  if (ia.width != ib.width || ia.height != ib.height)
    throw Error(fmt::format("{}: size {}x{} differs from {} ({}x{})", a, ia.width, ia.height, b, ib.width, ib.height));
  if (!diff.empty()) {
    prepareOutput(diff);
    writeImage(diff, absDifference(ia, ib));
  }
  fmt::print("{}\n", formatComparison(compareImages(ia, ib)));
  return 0;
}

}  // namespace plc::cli
