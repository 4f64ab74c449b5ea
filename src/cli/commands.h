#pragma once
// The plc subcommands. Each returns the process exit code.
#include <cstdint>
#include <string>
#include <vector>

namespace plc {
struct LoadedScene;
}

namespace plc::cli {

struct RenderOptions {
  std::string scene;
  std::vector<std::string> outputs;  // default: out/<scene>.exr and out/<scene>.png
  std::string integrator = "path";
  int spp = 1;
  int iterations = 0;  // 0: 16 passes unless --time is given
  double time = 0.0;
  uint64_t seed = 0;
  int threads = 0;  // 0: all cores
  int width = 0, height = 0;  // 0: the camera's
  int maxDepth = -1;
  float exposure = 0.f;
  bool quiet = false;
  // Lightcuts and brute-force VPL integrators.
  size_t vpls = 100000;
  float error = 0.02f;
  int maxCut = 1000;
  float clamp = 0.f;  // 0: scene-scale default
  bool stats = false;
  std::string aov;  // "cutsize"
};

// The scene is loaded by the caller, which first applies its "render" defaults to opt.
int runRender(const RenderOptions& opt, LoadedScene& loaded);
int runInfo(const std::string& scene);
int runCompare(const std::string& a, const std::string& b, const std::string& diff);

}  // namespace plc::cli
