#include "test_util.h"

#include <cmath>

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <random>
#include <sstream>

#include "accel/tracer.h"
#include "image/metrics.h"
#include "render/film.h"
#include "render/path_renderer.h"

namespace plc::test {

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  std::random_device rd;
  m_path = std::filesystem::temp_directory_path() /
           ("plc-test-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + "-" + std::to_string(rd()));
  std::filesystem::create_directories(m_path);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(m_path, ec);
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string sourcePath(const std::string& relative) { return std::string(PLC_SOURCE_DIR) + "/" + relative; }

Image renderPath(const Scene& scene, int spp, int passes, uint64_t seed, PathSettings settings) {
  Tracer tracer(scene);
  PathRenderer renderer(scene, tracer, settings, spp, seed);
  Film film(scene.camera.width, scene.camera.height);
  for (int i = 0; i < passes; ++i) film.addPass(renderer.renderPass(i).image);
  return film.average();
}

std::vector<double> lightcutsPassMeans(const Scene& scene, const LightcutsSettings& s, int passes) {
  Tracer tracer(scene);
  LightcutsRenderer renderer(scene, tracer, s);
  std::vector<double> means;
  for (int i = 0; i < passes; ++i) means.push_back(imageMean(renderer.renderPass(i).image));
  return means;
}

MeanSe meanAndStandardError(const std::vector<double>& samples) {
  MeanSe r;
  if (samples.empty()) return r;
  for (double v : samples) r.mean += v;
  r.mean /= double(samples.size());
  if (samples.size() < 2) return r;
  double var = 0;
  for (double v : samples) var += (v - r.mean) * (v - r.mean);
  r.se = std::sqrt(var / double(samples.size() - 1) / double(samples.size()));
  return r;
}

CommandResult runPlc(const std::string& args) {
  TempDir dir;
  std::string outFile = dir.file("stdout"), errFile = dir.file("stderr");
  std::string cmd = std::string(PLC_BINARY) + " " + args + " >" + outFile + " 2>" + errFile + " </dev/null";
  int status = std::system(cmd.c_str());
  CommandResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readFile(outFile);
  r.err = readFile(errFile);
  return r;
}

}  // namespace plc::test
