// plc converge: the convergence experiment of Davidovic et al. 2012 (Figure 1, right): RMS of
// the running average against a reference over time, one run per clamping exponent alpha,
// and optionally the path tracer at equal time. One CSV, one log-log plot.
#include <fmt/core.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>

#include "accel/tracer.h"
#include "cli/cli_util.h"
#include "cli/commands.h"
#include "core/error.h"
#include "image/image_io.h"
#include "image/metrics.h"
#include "render/progress.h"
#include "render/progressive.h"
#include "scene/scene_loader.h"

namespace plc::cli {
namespace fs = std::filesystem;

int runConverge(const ConvergeOptions& opt, LoadedScene& loaded) {
  Scene& scene = loaded.scene;
  applyResolution(opt.render, scene);
  Image ref = readImage(opt.reference);
  if (ref.width != scene.camera.width || ref.height != scene.camera.height)
    throw fileError(opt.reference, fmt::format("reference is {}x{}, the render {}x{}", ref.width, ref.height,
                                               scene.camera.width, scene.camera.height));
  std::string plot = opt.plot.empty() ? (fs::path(opt.csv).replace_extension(".png")).string() : opt.plot;
  prepareOutput(plot);
  if (fs::path(opt.csv).has_parent_path()) fs::create_directories(fs::path(opt.csv).parent_path());
  std::string tmpCsv = opt.csv + ".tmp";
  std::FILE* csv = std::fopen(tmpCsv.c_str(), "w");
  if (!csv) throw fileError(opt.csv, std::string("cannot write: ") + std::strerror(errno));
  std::fprintf(csv, "config,alpha,compensate,iteration,seconds,clamp,vpls,mean_cut,compensation_hits,rms,relmse\n");

  std::unique_ptr<tbb::global_control> threads;
  if (opt.render.threads > 0)
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    size_t(opt.render.threads));
  int threadCount = opt.render.threads > 0 ? opt.render.threads : tbb::info::default_concurrency();
  Tracer tracer(scene);

  struct Config {
    std::string name;
    RenderOptions ro;
  };
  std::vector<Config> configs;
  for (bool comp : opt.compensation)
    for (float a : opt.alphas) {
      Config c{fmt::format("alpha={:.3g}{}", a, comp ? " compensated" : ""), opt.render};
      c.ro.integrator = "lightcuts";
      c.ro.alpha = a;
      c.ro.compensate = comp;
      applyIntegratorSpp(c.ro);  // after compensate: the compensation rays are chosen only with it
      configs.push_back(c);
    }
  if (opt.withPath) {
    Config c{"path", opt.render};
    c.ro.integrator = "path";
    c.ro.compensate = false;  // the scene's render block may ask it of the VPL integrators
    configs.push_back(c);
  }
  std::vector<std::string> summary;
  for (const Config& c : configs) {
    RendererSetup setup = makeRenderer(c.ro, scene, tracer, threadCount);
    Film film(scene.camera.width, scene.camera.height);
    StopCondition stop;
    stop.seconds = opt.time;
    ProgressReporter progress(opt.render.quiet);
    ImageComparison last;
    // With --images, also the average after the largest power-of-two pass count up to half
    // the passes: against the final image it measures the final image's own noise
    // (tools/bias_check.py). The last two powers of two are kept until the end.
    Image early, previous;
    int earlyPasses = 0, previousPasses = 0;
    if (!opt.render.quiet) fmt::print(stderr, "converge: {} for {:.0f}s\n", c.name, opt.time);
    ProgressiveResult res = renderProgressive(*setup.renderer, film, stop, [&](const PassEvent& ev, const Film& f) {
      last = compareImages(f.average(), ref);
      IterationStats it = setup.lightcuts ? setup.lightcuts->lastStats() : IterationStats{};
      size_t vpls = it.vpls();
      std::fprintf(csv, "%s,%s,%d,%d,%.4f,%.6g,%zu,%.2f,%llu,%.8g,%.8g\n", c.name.c_str(),
                   setup.lightcuts ? fmt::format("{:.6g}", c.ro.alpha).c_str() : "", c.ro.compensate ? 1 : 0, ev.pass,
                   ev.elapsed, it.clamp, vpls, it.meanCut, (unsigned long long)it.compensationHits, last.rms,
                   last.relmse);
      std::fflush(csv);
      if (opt.images && (ev.pass & (ev.pass - 1)) == 0) {
        previous = std::move(early);
        previousPasses = earlyPasses;
        early = f.average();
        earlyPasses = ev.pass;
      }
      progress.update(ev);
    });
    progress.finish();
    if (opt.images) {
      std::string slug;
      for (char ch : c.name) slug += ch == ' ' ? '-' : ch == '=' ? '_' : ch;
      fs::path p(opt.csv);
      std::string file = (p.parent_path() / (p.stem().string() + "-" + slug + ".exr")).string();
      prepareOutput(file);
      writeImage(file, film.average());
      if (2 * earlyPasses > res.passes) {
        early = std::move(previous);
        earlyPasses = previousPasses;
      }
      if (earlyPasses > 0 && earlyPasses < res.passes) {
        std::string earlyFile =
            (p.parent_path() / fmt::format("{}-{}-early-{}.exr", p.stem().string(), slug, earlyPasses)).string();
        writeImage(earlyFile, early);
      }
    }
    summary.push_back(fmt::format("{}: {} iterations in {:.1f}s, rms={:.6g} relmse={:.6g}", c.name, res.passes,
                                  res.seconds, last.rms, last.relmse));
  }
  std::fclose(csv);
  std::error_code ec;
  fs::rename(tmpCsv, opt.csv, ec);
  if (ec) throw fileError(opt.csv, "cannot write: " + ec.message());
  for (const std::string& s : summary) fmt::print("{}\n", s);

  // The plot: Debian's python3-matplotlib (make plot-deps installs it).
  std::string cmd = fmt::format("/usr/bin/python3 '{}/plot_convergence.py' '{}' '{}' 2>&1", PLC_TOOLS_DIR, opt.csv, plot);
  int rc = std::system(cmd.c_str());
  if (rc != 0) {
    fmt::print(stderr, "plc: warning: could not plot {} (install python3-matplotlib: make plot-deps); the CSV is {}\n",
               plot, opt.csv);
  } else if (!opt.render.quiet) {
    fmt::print(stderr, "converge: wrote {} and {}\n", opt.csv, plot);
  }
  return 0;
}

}  // namespace plc::cli
