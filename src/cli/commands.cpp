// plc render, reference, info and compare.
#include "cli/commands.h"

#include <fmt/core.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <unistd.h>
#include <memory>

#include "accel/tracer.h"
#include "cli/cli_util.h"
#include "core/error.h"
#include "dist/distributed.h"
#include "image/image_io.h"
#include "image/metrics.h"
#include "render/checkpoint.h"
#include "render/progress.h"
#include "render/progressive.h"
#include "scene/scene_loader.h"

namespace plc::cli {
namespace fs = std::filesystem;

namespace {

std::string statsJson(const std::string& name, const IterationStats& t, const ProgressiveResult& res, float b1,
                      bool compensate) {
  size_t vpls = t.vpls();
  return fmt::format(
      "{{\"integrator\": \"{}\", \"iterations\": {}, \"vpls\": {}, \"vpls_omni\": {}, \"vpls_oriented\": {}, "
      "\"vpls_directional\": {}, \"vpls_glossy\": {}, \"vpls_indirect\": {}, \"clamp_first\": {:.6g}, "
      "\"clamp_last\": {:.6g}, \"compensate\": {}, \"compensation_rays\": {}, \"compensation_hits\": {}, "
      "\"compensation_shadow_rays\": {}, \"direct_rays\": {}, \"emission_rays\": {}, \"emission_pixels\": {}, \"gather_path_rays\": {}, \"rays\": {}, \"rays_per_render_second\": {:.4g}, "
      "\"vpl_seconds\": {:.4f}, \"tree_build_seconds\": {:.4f}, \"tree_bytes\": {}, \"bytes_per_vpl\": {:.1f}, "
      "\"mean_cut\": {:.2f}, \"max_cut\": {}, \"shadow_rays\": {}, \"render_seconds\": {:.4f}, "
      "\"pilot_seconds\": {:.4f}, \"spp_chosen\": {}, \"compensation_samples_chosen\": {}, \"total_seconds\": {:.4f}, \"nonfinite_samples\": {}, \"peak_rss_bytes\": {}}}",
      name, res.passes, vpls, t.vplsByKind[0], t.vplsByKind[1], t.vplsByKind[2], t.vplsByKind[3], t.indirectVpls, b1,
      t.clamp, compensate, t.compensationRays, t.compensationHits, t.compensationShadowRays, t.directRays, t.emissionRays, t.emissionPixels, t.gatherPathRays, res.rays,
      t.renderSeconds > 0 ? double(res.rays) / t.renderSeconds : 0.0, t.vplSeconds, t.buildSeconds, t.treeBytes, vpls > 0 ? double(t.treeBytes) / double(vpls) : 0.0, t.meanCut,
      t.maxCut, t.shadowRays, t.renderSeconds, t.pilotSeconds, t.chosenSpp, t.chosenCompensationSamples, res.seconds, res.nonFinite, peakRssBytes());
}

// out/x.exr + cutsize -> out/x_cutsize.exr
std::string aovOutput(const std::string& main, const std::string& aov) {
  fs::path p(main);
  std::string ext = lowerExtension(main) == ".png" ? ".exr" : p.extension().string();
  return (p.parent_path() / (p.stem().string() + "_" + aov + ext)).string();
}

// The --log CSV: one row per iteration, flushed as it goes so a crash keeps what was done.
// A resumed render appends to it.
class IterationLog {
 public:
  IterationLog(const std::string& path, bool withReference, bool append) : m_path(path) {
    if (path.empty()) return;
    fs::path parent = fs::path(path).parent_path();
    if (!parent.empty()) fs::create_directories(parent);
    bool fresh = !append || !fs::exists(path);
    m_file = std::fopen(path.c_str(), fresh ? "w" : "a");
    if (!m_file) throw fileError(path, std::string("cannot write: ") + std::strerror(errno));
    if (fresh)
      std::fprintf(m_file, "iteration,seconds,clamp,vpls,mean_cut,compensation_hits%s\n",
                   withReference ? ",rms,relmse" : "");
  }
  ~IterationLog() {
    if (m_file) std::fclose(m_file);
  }
  void row(int iteration, double seconds, float clamp, size_t vpls, double meanCut, uint64_t compensationHits,
           const ImageComparison* cmp) {
    if (!m_file) return;
    std::fprintf(m_file, "%d,%.4f,%.6g,%zu,%.2f,%llu", iteration, seconds, clamp, vpls, meanCut,
                 (unsigned long long)compensationHits);
    if (cmp) std::fprintf(m_file, ",%.8g,%.8g", cmp->rms, cmp->relmse);
    std::fprintf(m_file, "\n");
    std::fflush(m_file);
  }

 private:
  std::string m_path;
  std::FILE* m_file = nullptr;
};

// SIGINT/SIGTERM: the first asks the render to stop after the pass in flight and save; the
// second exits at once (outputs and checkpoints are written atomically, so the last good ones
// stay intact).
std::atomic<int> g_interrupts{0};

extern "C" void onInterrupt(int) {
  if (g_interrupts.fetch_add(1) == 0) {
    const char msg[] = "\nplc: interrupted: finishing the iteration in flight (interrupt again to quit at once)\n";
    ssize_t ignored = write(2, msg, sizeof msg - 1);
    (void)ignored;
  } else {
    const char msg[] = "\nplc: interrupted again: exiting now (the last written image and checkpoint are intact)\n";
    ssize_t ignored = write(2, msg, sizeof msg - 1);
    (void)ignored;
    _exit(130);
  }
}

std::string defaultCheckpointPath(const std::string& output) {
  fs::path p(output);
  return (p.parent_path() / (p.stem().string() + ".ckpt")).string();
}

}  // namespace

int runRender(const RenderOptions& opt, LoadedScene& loaded, const Checkpoint* resume) {
  Scene& scene = loaded.scene;
  applyResolution(opt, scene);
  std::vector<std::string> outputs = opt.outputs;
  if (outputs.empty()) {
    std::string stem = fs::path(opt.scene).stem().string();
    outputs = {"out/" + stem + ".exr", "out/" + stem + ".png"};
  }
  // Under mpirun every rank renders; rank 0 alone writes images, logs and checkpoints.
  const dist::World& world = dist::world();
  const bool root = world.rank == 0;
  if (root)
    for (const std::string& o : outputs) prepareOutput(o);
  if (!opt.aov.empty() && opt.integrator == "path")
    throw Error("--aov " + opt.aov + " needs --integrator lightcuts or vpl");
  Image reference;
  if (!opt.reference.empty() && root) {
    reference = readImage(opt.reference);
    if (reference.width != scene.camera.width || reference.height != scene.camera.height)
      throw fileError(opt.reference, fmt::format("reference is {}x{}, the render {}x{}", reference.width,
                                                 reference.height, scene.camera.width, scene.camera.height));
  }

  std::unique_ptr<tbb::global_control> threads;
  if (opt.threads > 0)
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(opt.threads));
  int threadCount = opt.threads > 0 ? opt.threads : tbb::info::default_concurrency();

  Tracer tracer(scene);
  RendererSetup setup = makeRenderer(opt, scene, tracer, threadCount);
  PassRenderer& renderer = *setup.renderer;
  LightcutsRenderer* lightcuts = setup.lightcuts;

  // What a checkpoint records: the options with the VPL count as resolved (a memory budget
  // depends on the thread count), and the scene's files.
  RenderOptions resolved = opt;
  if (lightcuts) {
    resolved.vpls = lightcuts->settings().vpls;
    resolved.vplsGiven = true;
  }
  uint64_t sceneHash = hashFiles(loaded.files);
  if (resume && resume->sceneHash != sceneHash)
    throw fileError(opt.resume, "the scene files changed since this checkpoint was written (" + opt.scene + ")");
  std::string checkpointPath = opt.checkpoint.empty() ? defaultCheckpointPath(outputs.front()) : opt.checkpoint;

  StopCondition stop;
  stop.seconds = opt.time;
  stop.passes = opt.iterations > 0 ? opt.iterations : (opt.time > 0 ? 0 : 16);
  Film film(scene.camera.width, scene.camera.height);
  std::unique_ptr<Film> cutFilm;
  if (!opt.aov.empty()) cutFilm = std::make_unique<Film>(scene.camera.width, scene.camera.height);
  if (resume) {
    if (resume->width != scene.camera.width || resume->height != scene.camera.height ||
        resume->cutSums.empty() != !cutFilm)
      throw fileError(opt.resume, "checkpoint does not match the render's resolution or AOVs");
    film.restore(resume->sums, resume->passes);
    if (cutFilm) cutFilm->restore(resume->cutSums, resume->passes);
  }
  auto saveCheckpoint = [&]() {
    Checkpoint c;
    c.scenePath = opt.scene;
    c.sceneHash = sceneHash;
    c.options = {{"image", imageOptions(resolved)}, {"run", runOptions(resolved)}};
    c.passes = film.passes();
    c.width = film.width();
    c.height = film.height();
    c.sums = film.sums();
    if (cutFilm) c.cutSums = cutFilm->sums();
    writeCheckpoint(checkpointPath, c);
  };
  std::string aovPath = opt.aov.empty() ? std::string() : aovOutput(outputs.front(), opt.aov);
  ProgressReporter progress(opt.quiet || !root);
  IterationLog log(root ? opt.log : std::string(), !reference.pixels.empty(), resume != nullptr);
  IterationStats total;
  auto writeAll = [&]() {
    Image img = film.average();
    for (const std::string& o : outputs) writeImage(o, img, opt.exposure);
    if (cutFilm) writeImage(aovPath, cutFilm->average());
  };
  auto lastWrite = std::chrono::steady_clock::now();
  g_interrupts = 0;
  std::signal(SIGINT, onInterrupt);
  std::signal(SIGTERM, onInterrupt);
  stop.interrupted = [] { return g_interrupts.load() > 0; };
  // After each pass, in index order: statistics, the AOV, the log row, outputs and checkpoints.
  // Passes in this run's statistics, and the film's pass count at the last event: an event
  // under mpirun --mpi-batch may stand for a block of passes.
  int statsPasses = 0, lastEventPass = film.passes();
  auto handlePass = [&](const PassEvent& ev, const Film& f, const IterationStats* itp, const Image* cut) {
    int count = ev.pass - lastEventPass;
    // A multiple of K passed since the last event (every event, for single passes).
    auto due = [&](int k) { return k > 0 && ev.pass / k > lastEventPass / k; };
    IterationStats it;
    if (itp) {
      it = *itp;
      statsPasses += count;
      total.add(it, count, statsPasses);
    }
    if (cutFilm && cut) cutFilm->addPass(*cut);
    if (!opt.log.empty()) {
      ImageComparison cmp;
      if (!reference.pixels.empty()) cmp = compareImages(f.average(), reference);
      log.row(ev.pass, ev.elapsed, it.clamp, it.vpls(), it.meanCut, it.compensationHits,
              reference.pixels.empty() ? nullptr : &cmp);
    }
    // Rewrite the outputs as the image converges: every K passes, or about every 10 s.
    bool write = opt.writeEvery > 0 ? due(opt.writeEvery)
                                    : std::chrono::steady_clock::now() - lastWrite > std::chrono::seconds(10);
    if (write && !(ev.totalPasses > 0 && ev.pass == ev.totalPasses)) {
      writeAll();
      lastWrite = std::chrono::steady_clock::now();
    }
    if (!opt.checkpoint.empty() && due(std::max(1, opt.checkpointEvery))) saveCheckpoint();
    lastEventPass = ev.pass;
    progress.update(ev);
  };
  ProgressiveResult res;
  std::vector<int> passesPerRank;
  if (world.size > 1) {
    if (opt.mpiBatch > 1 && cutFilm) throw Error("--aov " + opt.aov + " is not sent in --mpi-batch blocks: use --mpi-batch 1");
    auto extras = [&]() {
      dist::PassExtras e;
      if (lightcuts) {
        e.stats = lightcuts->lastStats();
        if (cutFilm) e.aov = lightcuts->aovImage();
      }
      return e;
    };
    dist::DistributedResult d = dist::renderDistributed(
        renderer, film, stop, extras, [&](const PassEvent& ev, const Film& f, const dist::PassExtras& e) {
          handlePass(ev, f, lightcuts ? &e.stats : nullptr, cutFilm ? &e.aov : nullptr);
        },
        opt.mpiBatch,
        [&](const Film& f) {
          // Save at once: mpirun kills the ranks about a second after an interrupt.
          writeAll();
          saveCheckpoint();
          fmt::print(stderr, "plc: interrupted: saved {} passes to {} and the image (passes in flight are added if mpirun lets them finish)\n",
                     f.passes(), checkpointPath);
        });
    res = d.progressive;
    passesPerRank = d.passesPerRank;
    if (!root) {
      std::signal(SIGINT, SIG_DFL);
      std::signal(SIGTERM, SIG_DFL);
      return 0;
    }
  } else {
    res = renderProgressive(renderer, film, stop, [&](const PassEvent& ev, const Film& f) {
      handlePass(ev, f, lightcuts ? &lightcuts->lastStats() : nullptr, cutFilm ? &lightcuts->aovImage() : nullptr);
    });
  }
  progress.finish();
  writeAll();
  if (!opt.checkpoint.empty() || res.interrupted) saveCheckpoint();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (cutFilm) outputs.push_back(aovPath);
  if (res.interrupted)
    fmt::print(stderr, "plc: interrupted after {} iterations; resume with: plc render --resume {}\n", res.passes,
               checkpointPath);

  std::string perRank;  // "2, 3": passes rendered by each rank this run (MPI)
  for (size_t r = 0; r < passesPerRank.size(); ++r) perRank += (r ? ", " : "") + std::to_string(passesPerRank[r]);
  if (opt.stats) {
    std::string json = lightcuts ? statsJson(renderer.name(), total, res, lightcuts->clamp(), opt.compensate)
                                 : fmt::format("{{\"integrator\": \"{}\", \"passes\": {}, \"render_seconds\": {:.4f}, \"rays\": {}, "
                                               "\"nonfinite_samples\": {}, \"peak_rss_bytes\": {}}}",
                                               renderer.name(), res.passes, res.seconds, res.rays, res.nonFinite, peakRssBytes());
    if (world.size > 1) {
      json.pop_back();
      json += fmt::format(", \"ranks\": {}, \"passes_per_rank\": [{}], \"threads_per_rank\": {}}}", world.size, perRank, threadCount);
    }
    fmt::print("{}\n", json);
    std::fflush(stdout);
  }
  if (world.size > 1 && !opt.quiet)
    fmt::print(stderr, "plc: {} ranks of {} threads; passes rendered by each rank: {}\n", world.size, threadCount, perRank);
  if (!opt.quiet) {
    // With the count chosen (autoSpp): the chosen mean, and the first two iterations' spp.
    std::string spp = lightcuts && total.chosenSpp > 0
                          ? fmt::format("{} spp (chosen; {} in the first two)", total.chosenSpp, opt.spp)
                          : std::to_string(opt.spp) + " spp";
    // And the compensation rays chosen with it.
    if (lightcuts && total.chosenCompensationSamples > 0)
      spp += fmt::format(" and {} compensation rays a sample (chosen; {} in the first two)",
                         total.chosenCompensationSamples, LightcutsSettings::kAutoCompensationPilot);
    fmt::print(stderr, "{}: {} {} x {} in {:.2f}s, {:.2f} Mrays/s; wrote", renderer.name(), res.passes,
               lightcuts ? "iterations" : "passes", spp, res.seconds,
               res.seconds > 0 ? double(res.rays) / res.seconds * 1e-6 : 0.0);
    for (const std::string& o : outputs) fmt::print(stderr, " {}", o);
    if (!opt.log.empty()) fmt::print(stderr, "; log {}", opt.log);
    fmt::print(stderr, "\n");
  }
  return 0;
}

int runInfo(const std::string& path) {
  LoadedScene loaded = loadSceneWithWarnings(path);
  const Scene& s = loaded.scene;
  RGB emitted{};
  for (int t : s.emitters) emitted += s.emission(size_t(t), 1.f / 3.f, 1.f / 3.f) * (s.triangleArea(size_t(t)) * kPi);
  fmt::print("scene: {}\n", path);
  fmt::print("triangles: {}\n", s.triangleCount());
  fmt::print("vertices: {}\n", s.positions.size());
  fmt::print("materials: {}\n", s.materials.size());
  fmt::print("textures: {}\n", s.textures.size());
  fmt::print("emitters: {} triangles, power {:.6g} {:.6g} {:.6g} W\n", s.emitters.size(), emitted.r, emitted.g, emitted.b);
  std::string env = !s.hasEnvironment ? "0 environment"
                    : s.environment.hasMap()
                        ? fmt::format("1 environment ({}x{} map)", s.environment.width, s.environment.height)
                        : "1 environment (uniform)";
  fmt::print("lights: {} point, {} directional, {}\n", s.pointLights.size(), s.directionalLights.size(), env);
  fmt::print("portals: {}, {:.6g} m^2\n", s.portals.size(), s.portalArea());
  fmt::print("bounds: [{:.6g} {:.6g} {:.6g}] - [{:.6g} {:.6g} {:.6g}]\n", s.bounds.lo.x, s.bounds.lo.y, s.bounds.lo.z,
             s.bounds.hi.x, s.bounds.hi.y, s.bounds.hi.z);
  fmt::print("camera: {}x{}\n", s.camera.width, s.camera.height);
  if (s.camera.filter == PixelFilter::Tent) fmt::print("pixel filter: tent, radius {:g}\n", s.camera.filterRadius);
  if (s.camera.filter == PixelFilter::Gaussian)
    fmt::print("pixel filter: gaussian, stddev {:g}, radius {:g}\n", s.camera.filterParam, s.camera.filterRadius);
  if (s.camera.filter == PixelFilter::Box) fmt::print("pixel filter: box\n");
  return 0;
}

int runCompare(const std::string& a, const std::string& b, const std::string& diff, int block) {
  Image ia = readImage(a), ib = readImage(b);
  if (ia.width != ib.width || ia.height != ib.height)
    throw Error(fmt::format("{}: size {}x{} differs from {} ({}x{})", a, ia.width, ia.height, b, ib.width, ib.height));
  if (!diff.empty()) {
    prepareOutput(diff);
    writeImage(diff, absDifference(ia, ib));
  }
  fmt::print("{}", formatComparison(compareImages(ia, ib)));
  if (block > 0) {
    BlockComparison bc = compareBlocks(ia, ib, block);
    fmt::print(" block={} blocks={} worst_block_rel={:.6g} worst_block_at={},{} blocks_within_3pct={:.4f}", bc.size,
               bc.blocks, bc.worstRel, bc.worstX, bc.worstY, bc.within3);
  }
  fmt::print("\n");
  return 0;
}

}  // namespace plc::cli
