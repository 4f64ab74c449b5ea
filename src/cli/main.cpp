// plc: the command line. Errors end as one line on stderr and exit code 2.
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <exception>

#include "cli/commands.h"
#include "core/error.h"
#include "scene/scene_loader.h"

namespace {

// The scene's "render" block gives defaults for options not given on the command line;
// its keys are the long option names.
void applySceneDefaults(CLI::App& app, const nlohmann::json& defaults, const std::string& scenePath) {
  for (auto it = defaults.begin(); it != defaults.end(); ++it) {
    const std::string& key = it.key();
    CLI::Option* opt = key == "scene" || key == "help" ? nullptr : app.get_option_no_throw("--" + key);
    if (!opt) throw plc::fileError(scenePath, "render: unknown key '" + key + "'");
    if (opt->count() > 0) continue;  // the command line wins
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"plc: a progressive Lightcuts renderer"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "plc 0.1");
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return std::string("plc: error: ") + e.what() + " (see plc --help)\n";
  });

  plc::cli::RenderOptions ro;
  CLI::App* render = app.add_subcommand("render", "Render a scene");
  render->add_option("scene", ro.scene, "Scene file (.json)")->required();
  render->add_option("-o,--output", ro.outputs, "Output image(s): .exr, .pfm or .png (repeatable)");
  render->add_option("--integrator", ro.integrator, "Integrator: path, lightcuts or vpl (brute force)")
      ->check(CLI::IsMember({"path", "lightcuts", "vpl"}));
  render->add_option("--spp", ro.spp, "Samples per pixel per pass")->check(CLI::Range(1, 1 << 20));
  render->add_option("--iterations", ro.iterations, "Number of passes (default 16 without --time)")
      ->check(CLI::Range(1, 1 << 30));
  render->add_option("--time", ro.time, "Stop after this many seconds, keeping whole passes")
      ->check(CLI::Range(0.0, 1e9));
  render->add_option("--seed", ro.seed, "Random seed");
  render->add_option("--threads", ro.threads, "Worker threads (0 = all cores)")->check(CLI::Range(0, 4096));
  render->add_option("--width", ro.width, "Image width (overrides the camera)")->check(CLI::Range(1, 16384));
  render->add_option("--height", ro.height, "Image height (overrides the camera)")->check(CLI::Range(1, 16384));
  render->add_option("--max-depth", ro.maxDepth, "Maximum bounces (-1 = unlimited, Russian roulette)")
      ->check(CLI::Range(-1, 1 << 20));
  render->add_option("--exposure", ro.exposure, "PNG exposure in stops")->check(CLI::Range(-100.0, 100.0));
  render->add_flag("-q,--quiet", ro.quiet, "No progress output");
  render->add_option("--vpls", ro.vpls, "VPLs per iteration, direct lights included")->check(CLI::Range(1, 1 << 30));
  render->add_option("--error", ro.error, "Lightcut error ratio")->check(CLI::Range(0.0, 1.0));
  render->add_option("--max-cut", ro.maxCut, "Largest cut size")->check(CLI::Range(1, 1 << 20));
  render->add_option("--clamp", ro.clamp, "Bound on the VPL geometry term (0: 1/(0.05 D)^2, D the visible scene size)")
      ->check(CLI::Range(0.0, 1e30));
  render->add_flag("--stats", ro.stats, "Print a JSON line of statistics on stdout");
  render->add_option("--aov", ro.aov, "Also write an AOV image: cutsize")->check(CLI::IsMember({"cutsize"}));

  std::string infoScene;
  CLI::App* info = app.add_subcommand("info", "Print scene statistics");
  info->add_option("scene", infoScene, "Scene file (.json)")->required();

  std::string cmpA, cmpB, cmpDiff;
  CLI::App* compare = app.add_subcommand("compare", "Compare image A against reference B");
  compare->add_option("a", cmpA, "Image (.exr or .pfm)")->required();
  compare->add_option("b", cmpB, "Reference image (.exr or .pfm)")->required();
  compare->add_option("--diff", cmpDiff, "Write |A-B| to this image");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (*render) {
      plc::LoadedScene loaded = plc::loadScene(ro.scene);
      applySceneDefaults(*render, loaded.renderDefaults, ro.scene);
      return plc::cli::runRender(ro, loaded);
    }
    if (*info) return plc::cli::runInfo(infoScene);
    if (*compare) return plc::cli::runCompare(cmpA, cmpB, cmpDiff);
  } catch (const std::exception& e) {
    fmt::print(stderr, "plc: error: {}\n", e.what());
    return 2;
  }
  return 2;
}
