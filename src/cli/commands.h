#pragma once
// The plc subcommands. Each returns the process exit code.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "render/adaptive.h"

namespace plc {
struct LoadedScene;
struct Checkpoint;
}

namespace plc::cli {

// Camera samples per pixel per iteration of the VPL integrators where neither the command
// line nor the scene says (--spp): one of them gets a lightcut (--cut-samples 1), each its
// own emission, sampled direct light and compensation.
constexpr int kLightcutsSpp = 8;

struct RenderOptions {
  std::string scene;
  std::vector<std::string> outputs;  // default: out/<scene>.exr and out/<scene>.png
  std::string integrator = "path";
  int spp = 1;
  bool sppGiven = false;  // --spp was set (on the command line or in the scene); else kLightcutsSpp for VPLs
  // lightcuts without a given --spp: kLightcutsSpp for iterations 0 and 1, then chosen from
  // them (LightcutsSettings::autoSpp; with adaptive camera samples only)
  bool autoSpp = false;
  // With autoSpp, compensation on and no --compensation-samples given (on the command line or
  // in the scene): the compensation rays are chosen with the count (autoCompensationSamples).
  bool compensationSamplesGiven = false;
  bool autoCompensationSamples = false;
  int iterations = 0;  // 0: 16 passes unless --time is given
  double time = 0.0;
  uint64_t seed = 0;
  int threads = 0;  // 0: all cores
  int width = 0, height = 0;  // 0: the camera's
  int maxDepth = -1;
  std::string sampling = "mis";  // path tracer: "mis", "light" (next-event estimation only) or "bsdf"
  float exposure = 0.f;
  bool quiet = false;
  bool strict = false;  // Mitsuba scenes: what plc does not support is an error, not a warning
  // Lightcuts and brute-force VPL integrators. The defaults are the settings that won at equal
  // time against the path tracer on every bundled scene and on the real interiors that no
  // setting was tuned on (docs/lightcuts.md, "Default settings"); a scene's render block and
  // the command line override each.
  size_t vpls = 20000;
  bool vplsGiven = false;  // --vpls was set (on the command line or in the scene)
  float error = 0.02f;
  int maxCut = 100;
  float clamp = 0.f;  // 0: scene-scale default
  bool stats = false;
  std::string aov;  // "cutsize" or "samples"
  // Progressive lightcuts.
  float alpha = 2.f / 3.f;
  bool compensate = true;    // clamping compensation (Kollig & Keller 2004)
  std::string direct = "sample";  // direct light of area lights and the environment: "vpl" or "sample"
  int directSamples = 1;
  int compensationCut = 0;  // largest cut at a compensation vertex; 0: path-traced
  int compensationSamples = 1;  // compensation rays per camera sample
  int cutSamples = 1;  // lightcuts per pixel per iteration, of the spp camera samples; 0: all
  int cutShare = 2;    // cut sharing in blocks of this many pixels square; 1: none
  int emissionSamples = -1;  // camera rays per pixel that see emitters and the sky only, where they are seen
  bool sampledReps = false;  // glossy VPL clusters shaded by lights drawn at the shading point
  bool adaptive = true;      // camera samples per pixel from what the first iteration measured (render/adaptive.h)
  std::string memoryBudget;  // e.g. "1.5G"; empty: none
  int writeEvery = 0;        // rewrite outputs every K passes; 0: about every 10 s
  std::string log;           // CSV, one row per iteration
  std::string reference;     // image for the log's RMS / relMSE
  // Interrupt and resume.
  std::string checkpoint;  // write checkpoints here (and on an interrupt); empty: out/<scene>.ckpt on interrupt only
  int checkpointEvery = 1;
  // Under mpirun: passes per message from each rank other than 0 (src/dist/distributed.h).
  int mpiBatch = 1;
  std::string resume;  // continue from this checkpoint
};

// --spp where neither the command line nor the scene gave it: kLightcutsSpp for the VPL
// integrators (the path tracer keeps its 1 a pass).
inline void applyIntegratorSpp(RenderOptions& o) {
  if (o.integrator != "path" && !o.sppGiven) o.spp = kLightcutsSpp;
  // Where the renderer chooses (LightcutsSettings::autoSpp).
  o.autoSpp = o.integrator == "lightcuts" && !o.sppGiven && sppCanBeChosen(o.adaptive, o.spp, o.cutSamples);
  o.autoCompensationSamples = o.autoSpp && o.compensate && !o.compensationSamplesGiven;
}

// The options that shape the image (a resumed render must use the same ones), and the
// rest of a run (outputs, stopping), as JSON with the long option names as keys.
nlohmann::json imageOptions(const RenderOptions& o);
nlohmann::json runOptions(const RenderOptions& o);
// Sets the options in j (keys as above) on o.
void setOptions(const nlohmann::json& j, RenderOptions& o);
// A checkpoint's image options, written before some option existed, with that option as the
// render had it (off).
void addOptionsAddedSince(nlohmann::json& image);

struct ConvergeOptions {
  RenderOptions render;  // integrator settings shared by every configuration
  std::string reference;
  std::vector<float> alphas = {0.f, 1.f / 3.f, 2.f / 3.f, 1.f, 1.5f};
  double time = 60.0;  // seconds per configuration
  bool withPath = false;
  std::vector<bool> compensation = {false};  // each alpha runs once per entry: off, on
  bool images = false;  // write each configuration's final image beside the CSV
  std::string csv = "out/converge.csv";
  std::string plot;  // default: the CSV's name with .png
};

// The scene is loaded by the caller, which first applies its "render" defaults to opt.
// With resume, the film starts from the checkpoint (whose options opt already holds).
int runRender(const RenderOptions& opt, LoadedScene& loaded, const Checkpoint* resume = nullptr);
int runConverge(const ConvergeOptions& opt, LoadedScene& loaded);
int runInfo(const std::string& scene);
int runCompare(const std::string& a, const std::string& b, const std::string& diff, int block = 0);

}  // namespace plc::cli
