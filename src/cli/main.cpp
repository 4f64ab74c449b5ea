// plc: the command line. Errors end as one line on stderr and exit code 2.
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <exception>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <sstream>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "dist/distributed.h"
#include "core/error.h"
#include "render/checkpoint.h"
#include "scene/scene_loader.h"

namespace {

using plc::cli::RenderOptions;

// converge --compensation: "off", "on" or "off,on" (either order); empty: as --compensate.
std::vector<bool> parseCompensation(const std::string& text, bool compensate) {
  if (text.empty()) return {compensate};
  std::vector<bool> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item != "off" && item != "on") throw plc::Error("--compensation: '" + item + "' is neither off nor on");
    bool v = item == "on";
    if (std::find(out.begin(), out.end(), v) == out.end()) out.push_back(v);
  }
  if (out.empty()) throw plc::Error("--compensation: give off, on or off,on");
  return out;
}

// Options shared by render, reference and converge.
void addRenderOptions(CLI::App* app, RenderOptions& ro, bool lightcuts, bool sceneRequired = true) {
  CLI::Option* scene = app->add_option("scene", ro.scene, "Scene file (.json)");
  if (sceneRequired) scene->required();
  app->add_option("--spp", ro.spp, "Samples per pixel per pass / iteration (default 1; vpl: 8; lightcuts: 8 in the first two iterations, then chosen from them, from 4 to 64, where the error at equal time is least)")->check(CLI::Range(1, 1 << 20));
  app->add_option("--seed", ro.seed, "Random seed");
  app->add_option("--threads", ro.threads, "Worker threads (0 = all cores)")->check(CLI::Range(0, 4096));
  app->add_option("--width", ro.width, "Image width (overrides the camera)")->check(CLI::Range(1, plc::kMaxResolution));
  app->add_option("--height", ro.height, "Image height (overrides the camera)")->check(CLI::Range(1, plc::kMaxResolution));
  app->add_option("--max-depth", ro.maxDepth, "Path tracer: maximum bounces (-1 = unlimited, Russian roulette)")
      ->check(CLI::Range(-1, 1 << 20));
  app->add_option("--sampling", ro.sampling,
                  "Path tracer: mis (light and BSDF samples, power heuristic), light (light samples only) or bsdf "
                  "(BSDF samples only: point and directional lights go unseen)")
      ->check(CLI::IsMember({"mis", "light", "bsdf"}));
  app->add_flag("--strict", ro.strict, "Mitsuba scenes: an unsupported feature is an error, not a warning");
  app->add_flag("-q,--quiet", ro.quiet, "No progress output");
  if (!lightcuts) return;
  app->add_option("--vpls", ro.vpls, "VPLs per iteration, direct lights included (default 20000)")
      ->check(CLI::Range(1, 1 << 30))
      ->each([&ro](const std::string&) { ro.vplsGiven = true; });
  app->add_option("--error", ro.error, "Lightcut error ratio")->check(CLI::Range(0.0, 1.0));
  app->add_option("--max-cut", ro.maxCut, "Largest cut size")->check(CLI::Range(1, 1 << 20));
  app->add_option("--clamp", ro.clamp,
                  "First iteration's bound b1 on the VPL geometry term (0: 1/(0.01 D)^2, D the visible scene size; 1/(0.1 D)^2 with path-traced compensation)")
      ->check(CLI::Range(0.0, 1e30));
  app->add_option("--alpha", ro.alpha, "Clamp relaxation b_i = b1 * i^alpha (0: none)")->check(CLI::Range(0.0, 10.0));
  app->add_flag("--compensate,!--no-compensate", ro.compensate,
                "Clamping compensation (Kollig & Keller 2004): recover what the clamp removes, without bias "
                "(--no-compensate: off, whatever the scene says)");
  app->add_option("--direct", ro.direct,
                  "Direct light of area lights and the sky: vpl (VPLs in the cut) or sample (next-event "
                  "estimation with MIS at every shading point; VPLs carry indirect light only)")
      ->check(CLI::IsMember({"vpl", "sample"}));
  app->add_option("--direct-samples", ro.directSamples, "With --direct sample: light and BSDF samples per shading point")
      ->check(CLI::Range(1, 1 << 16));
  app->add_option("--compensation-cut", ro.compensationCut,
                  "With --compensate: largest cut at a compensation vertex (0: path-trace the light leaving it)")
      ->check(CLI::Range(0, 1 << 20));
  app->add_option("--compensation-samples", ro.compensationSamples,
                  "With --compensate: compensation rays per camera sample at its first shading point (the first "
                  "shares the direct light's BSDF ray; default: chosen with the camera samples where those are "
                  "chosen, else 1)")
      ->check(CLI::Range(1, 1 << 16));
  app->add_option("--cut-samples", ro.cutSamples,
                  "Lightcuts per pixel per iteration: of the --spp camera samples, this many (at random among the "
                  "surface hits) get a lightcut; every sample gets its emission and sampled direct light (0: all)")
      ->check(CLI::Range(0, 1 << 20));
  app->add_option("--cut-share", ro.cutShare,
                  "Cut sharing: in blocks of N x N pixels, the first lightcut chosen is shaded, unbiased, at the "
                  "block's other cuts whose shading points are alike, instead of being chosen again (1: none)")
      ->check(CLI::Range(1, 64));
  app->add_option("--emission-samples", ro.emissionSamples,
                  "Camera rays per pixel per iteration, in the pixels where an emitter or the sky seen directly has an edge, "
                  "that count only what they see there: anti-aliasing of visible lights at the cost of camera rays "
                  "(default -1: automatic, at most 64 and about one per camera sample over the image; 0: none)")
      ->check(CLI::Range(-1, 1 << 16));
  app->add_flag("--sampled-reps,!--no-sampled-reps", ro.sampledReps,
               "Shade each cluster of glossy VPLs in the cut by a light drawn at the shading point, down the "
               "light tree by the children's error bounds there, instead of by its build-time representative: "
               "unbiased either way; this lowers the heavy tail of the few glossy VPLs whose lobes point at a "
               "surface, at more cost per cut and more per-pixel noise at equal time (default off)");
  app->add_flag("--adaptive,!--no-adaptive", ro.adaptive,
               "Adaptive camera samples: the first iteration also measures each pixel's variance of one "
               "camera sample, its cost and its brightness; every later iteration gives each pixel between "
               "--spp / 2 and 8 --spp samples, --spp on average by cost, where they lower the error most");
  app->add_option("--memory-budget", ro.memoryBudget,
                  "Memory for one iteration's VPLs, trees and buffers, e.g. 1.5G: sets the VPL count");
}

// The scene's "render" block gives defaults for options not given on the command line; its
// keys are the long option names of `plc render`. Keys that this subcommand does not take
// are ignored; keys that `plc render` does not know are errors.
void applySceneDefaults(CLI::App& app, const CLI::App& render, const nlohmann::json& defaults,
                        const std::string& scenePath) {
  for (auto it = defaults.begin(); it != defaults.end(); ++it) {
    const std::string& key = it.key();
    bool known = key != "scene" && key != "help" && render.get_option_no_throw("--" + key) != nullptr;
    if (!known) throw plc::fileError(scenePath, "render: unknown key '" + key + "'");
    CLI::Option* opt = app.get_option_no_throw("--" + key);
    if (!opt || opt->count() > 0) continue;  // not for this command, or the command line wins
    const nlohmann::json& v = it.value();
    std::string s = v.is_string() ? v.get<std::string>() : v.dump();
    try {
      opt->add_result(s);
      opt->run_callback();
    } catch (const CLI::Error& e) {
      throw plc::fileError(scenePath, "render." + key + ": " + e.what());
    }
  }
}

// Whether the command line (or, after applySceneDefaults, the scene's render block) gave the
// option `name` ("--spp") to this command.
bool optionGiven(const CLI::App& app, const std::string& name) {
  const CLI::Option* opt = app.get_option_no_throw(name);
  return opt && opt->count() > 0;
}

std::vector<float> parseAlphas(const std::string& text) {
  std::vector<float> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t pos = 0;
      float a = std::stof(item, &pos);
      if (pos != item.size() || !(a >= 0.f && a <= 10.f)) throw std::invalid_argument(item);
      out.push_back(a);
    } catch (const std::exception&) {
      throw plc::Error("--alphas: '" + item + "' is not a number between 0 and 10");
    }
  }
  if (out.empty()) throw plc::Error("--alphas: give at least one value, e.g. 0,0.333,0.667,1,1.5");
  return out;
}

// plc render --resume CK [options]: the checkpoint's options, except those given now; an
// image-shaping option given now must agree with the checkpoint.
int resumeRender(CLI::App& render, RenderOptions& ro) {
  plc::Checkpoint ck = plc::readCheckpoint(ro.resume);
  if (ro.scene.empty()) ro.scene = ck.scenePath;
  nlohmann::json image = ck.options.at("image");
  plc::cli::addOptionsAddedSince(image);  // the options given now must agree with those too
  // What the command line gives now, with the checkpoint's integrator where it gives none (the
  // VPL integrators' options are compared only for them).
  plc::cli::RenderOptions probe = ro;
  if (!optionGiven(render, "--integrator") && image.contains("integrator"))
    probe.integrator = image["integrator"].get<std::string>();
  nlohmann::json given = plc::cli::imageOptions(probe);
  // A render whose camera samples (and compensation rays) are chosen per scene goes on with the
  // chosen counts (checked first: the check below would name the first two iterations' count
  // as the checkpoint's).
  struct Chosen {
    const char* option;
    const char* key;
    const char* what;
  };
  for (const Chosen& c : {Chosen{"--spp", "auto-spp", "camera samples"},
                          Chosen{"--compensation-samples", "auto-compensation-samples", "compensation rays"}})
    if (optionGiven(render, c.option) && image.value(c.key, false))
      throw plc::fileError(ro.resume, std::string(c.option) + " is incompatible with the checkpoint (its " + c.what +
                                          " are chosen per scene; resume without " + c.option + ")");
  for (auto it = image.begin(); it != image.end(); ++it) {
    if (optionGiven(render, "--" + it.key()) && given.contains(it.key()) && given[it.key()] != it.value())
      throw plc::fileError(ro.resume, "--" + it.key() + " " + given[it.key()].dump() + " is incompatible with the checkpoint (" +
                                          it.value().dump() + ")");
  }
  // Outputs and stopping: what the command line says now wins over the checkpoint.
  nlohmann::json run = ck.options.at("run");
  std::vector<std::string> givenNow;
  for (auto it = run.begin(); it != run.end(); ++it)
    if (optionGiven(render, "--" + it.key())) givenNow.push_back(it.key());
  for (const std::string& k : givenNow) run.erase(k);
  plc::cli::RenderOptions resumed = ro;
  plc::cli::setOptions(image, resumed);
  plc::cli::setOptions(run, resumed);
  // A path-traced checkpoint has no compensation key (a VPL option); the default must not
  // reach the path tracer, as in a fresh render (--compensate given now still is an error).
  if (resumed.integrator == "path" && !optionGiven(render, "--compensate")) resumed.compensate = false;
  plc::LoadedScene loaded = plc::cli::loadSceneWithWarnings(resumed.scene);
  return plc::cli::runRender(resumed, loaded, &ck);
}

}  // namespace

int run(int argc, char** argv) {
#if defined(__GLIBC__)
  // Large blocks (VPL sets, trees, images) always come from mmap and go back on free: glibc's
  // adaptive threshold would otherwise move them into arenas that fragment over iterations.
  mallopt(M_MMAP_THRESHOLD, 256 * 1024);
#endif
  CLI::App app{"plc: a progressive Lightcuts renderer"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "plc 0.1");
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return std::string("plc: error: ") + e.what() + " (see plc --help)\n";
  });

  RenderOptions ro;
  CLI::App* render = app.add_subcommand("render", "Render a scene");
  addRenderOptions(render, ro, true, false);  // the scene comes from the checkpoint with --resume
  render->add_option("-o,--output", ro.outputs, "Output image(s): .exr, .pfm or .png (repeatable)");
  render->add_option("--integrator", ro.integrator, "path, lightcuts (progressive) or vpl (brute force)")
      ->check(CLI::IsMember({"path", "lightcuts", "vpl"}));
  render->add_option("--iterations", ro.iterations, "Passes / iterations (default 16 without --time)")
      ->check(CLI::Range(1, 1 << 30));
  render->add_option("--time", ro.time, "Stop after this many seconds, keeping whole passes")->check(CLI::Range(0.0, 1e9));
  render->add_option("--exposure", ro.exposure, "PNG exposure in stops")->check(CLI::Range(-100.0, 100.0));
  render->add_option("--write-every", ro.writeEvery, "Rewrite the outputs every K iterations (0: about every 10 s)")
      ->check(CLI::Range(0, 1 << 30));
  render->add_option("--log", ro.log, "CSV log, one row per iteration");
  render->add_option("--reference", ro.reference, "Reference image (.exr/.pfm): the log gets RMS and relMSE");
  render->add_flag("--stats", ro.stats, "Print a JSON line of statistics on stdout");
  render->add_option("--aov", ro.aov,
                     "Also write an AOV image beside the first output (<output>_<aov>.exr), averaged over the iterations: "
                     "cutsize (each pixel's mean cut size) or samples (its camera samples per iteration, which "
                     "--adaptive sets)")
      ->check(CLI::IsMember({"cutsize", "samples"}));
  render->add_option("--checkpoint", ro.checkpoint,
                     "Write a checkpoint here every --checkpoint-every iterations (an interrupt always writes one)");
  render->add_option("--checkpoint-every", ro.checkpointEvery, "Iterations between checkpoints")
      ->check(CLI::Range(1, 1 << 30));
  render->add_option("--resume", ro.resume, "Continue the render saved in this checkpoint");
  render->add_option("--mpi-batch", ro.mpiBatch,
                     "Under mpirun: each rank sends the sum of K consecutive passes (less traffic to rank 0; "
                     "the image then equals a single process's within double rounding, not bit for bit)")
      ->check(CLI::Range(1, 1 << 20));

  RenderOptions refo;
  refo.spp = 4;
  refo.time = 600;
  CLI::App* reference = app.add_subcommand("reference", "Long path-traced render, the reference for converge");
  addRenderOptions(reference, refo, false);
  reference->add_option("-o,--output", refo.outputs, "Output image(s)")->required();
  reference->add_option("--time", refo.time, "Seconds to render (default 600)")->check(CLI::Range(0.0, 1e9));

  plc::cli::ConvergeOptions co;
  std::string alphas = "0,0.333,0.667,1,1.5";
  CLI::App* converge = app.add_subcommand("converge", "RMS against a reference over time, per alpha");
  addRenderOptions(converge, co.render, true);
  converge->add_option("--reference", co.reference, "Reference image (.exr/.pfm)")->required();
  converge->add_option("--alphas", alphas, "Clamp relaxation exponents, comma-separated");
  converge->add_option("--time", co.time, "Seconds per configuration")->check(CLI::Range(0.001, 1e9));
  converge->add_flag("--with-path", co.withPath, "Also run the path tracer for the same time");
  std::string compensation;
  converge->add_option("--compensation", compensation,
                       "off, on or off,on: run each alpha without and/or with clamping compensation "
                       "(default: as --compensate)");
  converge->add_option("-o,--output", co.csv, "CSV output (default out/converge.csv)");
  converge->add_flag("--images", co.images,
                     "Also write each configuration's final image beside the CSV: <csv>-<config>.exr");
  converge->add_option("--plot", co.plot, "PNG plot (default: the CSV's name with .png)");

  std::string infoScene;
  CLI::App* info = app.add_subcommand("info", "Print scene statistics");
  info->add_option("scene", infoScene, "Scene file (.json, or Mitsuba .xml)")->required();

  std::string cmpA, cmpB, cmpDiff;
  CLI::App* compare = app.add_subcommand("compare", "Compare image A against reference B");
  compare->add_option("a", cmpA, "Image (.exr or .pfm)")->required();
  compare->add_option("b", cmpB, "Reference image (.exr or .pfm)")->required();
  compare->add_option("--diff", cmpDiff, "Write |A-B| to this image");
  int cmpBlock = 0;
  compare->add_option("--block", cmpBlock, "Also compare means over N x N blocks: the worst block, relative to B")
      ->check(CLI::Range(1, 1 << 16));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (plc::dist::world().size > 1 && !*render) throw plc::Error("only `plc render` runs over MPI ranks");
    if (*render && !ro.resume.empty()) return resumeRender(*render, ro);
    if (*render && ro.scene.empty()) throw plc::Error("render: a scene file is required (or --resume CHECKPOINT)");
    if (*render || *reference) {
      CLI::App* sub = *render ? render : reference;
      RenderOptions& o = *render ? ro : refo;
      if (*reference) o.integrator = "path";
      plc::LoadedScene loaded = plc::cli::loadSceneWithWarnings(o.scene, o.strict);
      const bool compensateOnCommandLine = optionGiven(*sub, "--compensate");
      applySceneDefaults(*sub, *render, loaded.renderDefaults, o.scene);
      if (*reference) o.integrator = "path";  // whatever the scene's render block says
      o.sppGiven = optionGiven(*sub, "--spp");
      o.compensationSamplesGiven = optionGiven(*sub, "--compensation-samples");
      plc::cli::applyIntegratorSpp(o);
      // A render block's compensation is for the VPL integrators; the path tracer ignores it
      // (on the command line, --compensate with the path tracer is an error).
      if (o.integrator == "path" && !compensateOnCommandLine) o.compensate = false;
      return plc::cli::runRender(o, loaded);
    }
    if (*converge) {
      co.alphas = parseAlphas(alphas);
      plc::LoadedScene loaded = plc::cli::loadSceneWithWarnings(co.render.scene, co.render.strict);
      applySceneDefaults(*converge, *render, loaded.renderDefaults, co.render.scene);
      co.render.sppGiven = optionGiven(*converge, "--spp");  // each lightcuts configuration applies kLightcutsSpp
      co.render.compensationSamplesGiven = optionGiven(*converge, "--compensation-samples");
      // After the scene's defaults: its render block may turn compensation on.
      co.compensation = parseCompensation(compensation, co.render.compensate);
      return plc::cli::runConverge(co, loaded);
    }
    if (*info) return plc::cli::runInfo(infoScene);
    if (*compare) return plc::cli::runCompare(cmpA, cmpB, cmpDiff, cmpBlock);
  } catch (const std::exception& e) {
    // Under mpirun a rank other than 0 says its number, and one rank's error ends the job
    // (the others would wait for it forever).
    const plc::dist::World& w = plc::dist::world();
    if (w.rank == 0) fmt::print(stderr, "plc: error: {}\n", e.what());
    else fmt::print(stderr, "plc (rank {}): error: {}\n", w.rank, e.what());
    if (w.size > 1) {
      std::fflush(stderr);
      plc::dist::abortJob(2);
    }
    return 2;
  }
  return 2;
}

int main(int argc, char** argv) {
  // Under mpirun (and built with MPI) this process is one rank of a job; otherwise a job of one.
  plc::dist::init(argc, argv);
  int code = run(argc, argv);
  plc::dist::finalize();
  return code;
}
