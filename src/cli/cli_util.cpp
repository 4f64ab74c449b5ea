#include "cli/cli_util.h"

#include <fmt/core.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "image/image_io.h"
#include "render/path_renderer.h"
#include "scene/scene_loader.h"

namespace plc::cli {
namespace fs = std::filesystem;

LoadedScene loadSceneWithWarnings(const std::string& path, bool strict) {
  LoadedScene loaded = loadScene(path, strict);
  for (const std::string& w : loaded.warnings) fmt::print(stderr, "plc: warning: {}\n", w);
  return loaded;
}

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

size_t parseByteSize(const std::string& text) {
  size_t pos = 0;
  double v = 0;
  try {
    v = std::stod(text, &pos);
  } catch (const std::exception&) {
    throw Error("--memory-budget: '" + text + "' is not a size (use e.g. 1.5G, 512M)");
  }
  std::string unit = text.substr(pos);
  double scale = 1;
  if (unit == "" || unit == "B")
    scale = 1;
  else if (unit == "k" || unit == "K" || unit == "KB" || unit == "KiB")
    scale = 1024.0;
  else if (unit == "M" || unit == "MB" || unit == "MiB")
    scale = 1024.0 * 1024.0;
  else if (unit == "G" || unit == "GB" || unit == "GiB")
    scale = 1024.0 * 1024.0 * 1024.0;
  else
    throw Error("--memory-budget: unknown unit '" + unit + "' in '" + text + "' (use K, M or G)");
  if (!std::isfinite(v) || v <= 0 || v * scale > 1e15) throw Error("--memory-budget: '" + text + "' is out of range");
  return size_t(v * scale);
}

size_t peakRssBytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return size_t(std::stoull(line.substr(6))) * 1024;
  return 0;
}

void applyResolution(const RenderOptions& opt, Scene& scene) {
  if (opt.width <= 0 && opt.height <= 0) return;
  int w = opt.width > 0 ? opt.width : scene.camera.width;
  int h = opt.height > 0 ? opt.height : scene.camera.height;
  checkResolution(opt.scene, w, h);
  scene.camera.width = w;
  scene.camera.height = h;
}

RendererSetup makeRenderer(const RenderOptions& opt, const Scene& scene, const Tracer& tracer, int threads) {
  RendererSetup out;
  if (opt.integrator == "path" && opt.compensate)
    throw Error("--compensate applies to the lightcuts and vpl integrators, not to path (which does not clamp)");
  if (opt.integrator != "path" && opt.sampling != "mis")
    throw Error("--sampling applies to the path integrator (the VPL integrators' direct light is --direct)");
  if (opt.integrator == "path") {
    PathSettings ps;
    ps.maxDepth = opt.maxDepth;
    if (opt.sampling != "mis" && opt.sampling != "light" && opt.sampling != "bsdf")
      throw Error("unknown sampling '" + opt.sampling + "' (available: mis, light, bsdf)");
    ps.lightSampling = opt.sampling != "bsdf";
    ps.bsdfSampling = opt.sampling != "light";
    out.renderer = std::make_unique<PathRenderer>(scene, tracer, ps, opt.spp, opt.seed);
    return out;
  }
  if (opt.integrator != "lightcuts" && opt.integrator != "vpl")
    throw Error("unknown integrator '" + opt.integrator + "' (available: path, lightcuts, vpl)");
  LightcutsSettings ls;
  ls.vpls = opt.vpls;
  ls.errorRatio = opt.error;
  ls.maxCut = opt.maxCut;
  ls.clamp = opt.clamp;
  ls.alpha = opt.alpha;
  ls.compensate = opt.compensate;
  if (opt.direct != "vpl" && opt.direct != "sample")
    throw Error("unknown direct light mode '" + opt.direct + "' (available: vpl, sample)");
  ls.direct = opt.direct == "sample" ? LightcutsSettings::Direct::Sample : LightcutsSettings::Direct::Vpl;
  ls.directSamples = opt.directSamples;
  ls.cutSamples = opt.cutSamples;
  ls.cutShare = opt.cutShare;
  ls.emissionSamples = opt.emissionSamples;
  ls.adaptive = opt.adaptive;
  ls.sampledReps = opt.sampledReps;
  ls.nestedMaxCut = opt.compensationCut;
  ls.compensationSamples = opt.compensationSamples;
  ls.bruteForce = opt.integrator == "vpl";
  ls.spp = opt.spp;
  ls.autoSpp = opt.autoSpp;  // lightcuts only (applyIntegratorSpp)
  ls.autoCompensationSamples = opt.autoCompensationSamples;
  ls.seed = opt.seed;
  using Aov = LightcutsSettings::Aov;
  ls.aov = opt.aov == "cutsize" ? Aov::CutSize : opt.aov == "samples" ? Aov::Samples : Aov::None;
  if (!opt.memoryBudget.empty()) {
    // The budget holds one iteration's VPLs and trees and the render buffers; the count is
    // the same every iteration, so peak memory does not grow with iterations.
    size_t budget = parseByteSize(opt.memoryBudget);
    size_t buffers =
        renderBufferBytes(scene.camera.width, scene.camera.height, opt.maxCut, ls.aov != Aov::None, threads, ls.autoSpp,
                          ls.autoCompensationSamples);
    const double perVpl = peakBytesPerVpl(scene);
    size_t fits = budget > buffers ? size_t(double(budget - buffers) / perVpl) : 0;
    if (opt.vplsGiven) {
      if (opt.vpls > fits)
        throw Error(fmt::format("--vpls {} does not fit --memory-budget {}: at most {} VPLs fit ({:.0f} bytes each, {:.1f} MiB "
                                "of render buffers)",
                                opt.vpls, opt.memoryBudget, fits, perVpl, buffers / 1048576.0));
    } else {
      if (fits < 1000)
        throw Error(fmt::format("--memory-budget {} is too small: the render buffers alone take {:.1f} MiB",
                                opt.memoryBudget, buffers / 1048576.0));
      ls.vpls = fits;
    }
  }
  auto lc = std::make_unique<LightcutsRenderer>(scene, tracer, ls);
  out.lightcuts = lc.get();
  out.renderer = std::move(lc);
  return out;
}

}  // namespace plc::cli
