#include "cli/commands.h"

#include <fmt/core.h>
#include <tbb/global_control.h>

#include <filesystem>
#include <memory>

#include "accel/tracer.h"
#include "core/error.h"
#include "image/image_io.h"
#include "image/metrics.h"
#include "render/lightcuts_renderer.h"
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

// Running totals over iterations for --stats.
void accumulate(IterationStats& total, const IterationStats& it, int passesDone) {
  for (int k = 0; k < kLightKinds; ++k) total.vplsByKind[k] = it.vplsByKind[k];
  total.indirectVpls = it.indirectVpls;
  total.vplSeconds += it.vplSeconds;
  total.buildSeconds += it.buildSeconds;
  total.renderSeconds += it.renderSeconds;
  total.treeBytes = std::max(total.treeBytes, it.treeBytes);
  total.meanCut += (it.meanCut - total.meanCut) / passesDone;
  total.maxCut = std::max(total.maxCut, it.maxCut);
  total.shadowRays += it.shadowRays;
}

std::string statsJson(const std::string& name, const IterationStats& t, const ProgressiveResult& res, float clamp) {
  size_t vpls = t.vplsByKind[0] + t.vplsByKind[1] + t.vplsByKind[2];
  return fmt::format(
      "{{\"integrator\": \"{}\", \"iterations\": {}, \"vpls\": {}, \"vpls_omni\": {}, \"vpls_oriented\": {}, "
      "\"vpls_directional\": {}, \"vpls_indirect\": {}, \"clamp\": {:.6g}, \"vpl_seconds\": {:.4f}, "
      "\"tree_build_seconds\": {:.4f}, \"tree_bytes\": {}, \"bytes_per_vpl\": {:.1f}, \"mean_cut\": {:.2f}, "
      "\"max_cut\": {}, \"shadow_rays\": {}, \"render_seconds\": {:.4f}, \"total_seconds\": {:.4f}}}",
      name, res.passes, vpls, t.vplsByKind[0], t.vplsByKind[1], t.vplsByKind[2], t.indirectVpls, clamp, t.vplSeconds,
      t.buildSeconds, t.treeBytes, vpls > 0 ? double(t.treeBytes) / double(vpls) : 0.0, t.meanCut, t.maxCut,
      t.shadowRays, t.renderSeconds, res.seconds);
}

// out/x.exr + cutsize -> out/x_cutsize.exr
std::string aovOutput(const std::string& main, const std::string& aov) {
  fs::path p(main);
  std::string ext = lowerExtension(main) == ".png" ? ".exr" : p.extension().string();
  return (p.parent_path() / (p.stem().string() + "_" + aov + ext)).string();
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
  LightcutsRenderer* lightcuts = nullptr;
  if (opt.integrator == "path") {
    PathSettings ps;
    ps.maxDepth = opt.maxDepth;
    renderer = std::make_unique<PathRenderer>(scene, tracer, ps, opt.spp, opt.seed);
  } else if (opt.integrator == "lightcuts" || opt.integrator == "vpl") {
    LightcutsSettings ls;
    ls.vpls = opt.vpls;
    ls.errorRatio = opt.error;
    ls.maxCut = opt.maxCut;
    ls.clamp = opt.clamp;
    ls.bruteForce = opt.integrator == "vpl";
    ls.spp = opt.spp;
    ls.seed = opt.seed;
    ls.cutSizeAov = opt.aov == "cutsize";
    auto lc = std::make_unique<LightcutsRenderer>(scene, tracer, ls);
    lightcuts = lc.get();
    renderer = std::move(lc);
  } else {
    throw Error("unknown integrator '" + opt.integrator + "' (available: path, lightcuts, vpl)");
  }
  if (!opt.aov.empty() && !lightcuts) throw Error("--aov " + opt.aov + " needs --integrator lightcuts or vpl");

  StopCondition stop;
  stop.seconds = opt.time;
  stop.passes = opt.iterations > 0 ? opt.iterations : (opt.time > 0 ? 0 : 16);
  Film film(scene.camera.width, scene.camera.height);
  Film cutFilm(scene.camera.width, scene.camera.height);
  ProgressReporter progress(opt.quiet);
  IterationStats total;
  ProgressiveResult res = renderProgressive(*renderer, film, stop, [&](const PassEvent& ev, const Film&) {
    if (lightcuts) {
      accumulate(total, lightcuts->lastStats(), ev.pass);
      if (!opt.aov.empty()) cutFilm.addPass(lightcuts->cutSizeImage());
    }
    progress.update(ev);
  });
  progress.finish();

  Image img = film.average();
  for (const std::string& o : outputs) writeImage(o, img, opt.exposure);
  if (!opt.aov.empty()) {
    std::string aovPath = aovOutput(outputs.front(), opt.aov);
    writeImage(aovPath, cutFilm.average());
    outputs.push_back(aovPath);
  }
  if (opt.stats) {
    if (lightcuts)
      fmt::print("{}\n", statsJson(renderer->name(), total, res, lightcuts->clamp()));
    else
      fmt::print("{{\"integrator\": \"{}\", \"passes\": {}, \"render_seconds\": {:.4f}, \"rays\": {}}}\n",
                 renderer->name(), res.passes, res.seconds, res.rays);
  }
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
