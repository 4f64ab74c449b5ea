#pragma once
// Shared helpers for plc's tests.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "image/image.h"
#include "render/lightcuts_renderer.h"
#include "render/path_integrator.h"
#include "scene/scene.h"

namespace plc::test {

// A fresh directory under the system temp dir, removed with the object.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return m_path; }
  std::string file(const std::string& name) const { return (m_path / name).string(); }

 private:
  std::filesystem::path m_path;
};

void writeFile(const std::string& path, const std::string& text);
std::string readFile(const std::string& path);

// Path to a file of the source tree, e.g. sourcePath("scenes/furnace/furnace.json").
std::string sourcePath(const std::string& relative);

// Path-traced image of `scene`: passes x spp samples, averaged.
Image renderPath(const Scene& scene, int spp, int passes, uint64_t seed, PathSettings settings = {});

// The mean of independent samples (per-pass image means, say) and its standard error.
struct MeanSe {
  double mean = 0, se = 0;
};
MeanSe meanAndStandardError(const std::vector<double>& samples);

// Image means of `passes` lightcuts iterations (fresh VPLs and trees each) with settings s.
std::vector<double> lightcutsPassMeans(const Scene& scene, const LightcutsSettings& s, int passes);

// Sampled direct light with clamping compensation, 4 camera samples per pixel of which one
// gets a cut, no clamp relaxation: the statistical tests' common lightcuts settings.
inline LightcutsSettings sampledDirectSettings(size_t vpls, float clamp, uint64_t seed) {
  LightcutsSettings ls;
  ls.vpls = vpls;
  ls.clamp = clamp;
  ls.alpha = 0.f;
  ls.compensate = true;
  ls.direct = LightcutsSettings::Direct::Sample;
  ls.spp = 4;
  ls.cutSamples = 1;
  ls.seed = seed;
  return ls;
}

// Runs the plc binary with the given arguments; returns its exit code, and stdout and stderr.
struct CommandResult {
  int exitCode = -1;
  std::string out, err;
};
CommandResult runPlc(const std::string& args);

}  // namespace plc::test
