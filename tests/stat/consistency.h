#pragma once
// Consistency of an integrator against the path tracer, statistically: per-iteration means of
// the image and of its 8x8 blocks are the independent samples (the pixels of one iteration are
// not independent: one VPL set lights them all), compared by z-scores of their means.
#include <gtest/gtest.h>

#include <cmath>
#include <fmt/core.h>
#include <vector>

#include "accel/tracer.h"
#include "render/lightcuts_renderer.h"
#include "render/path_renderer.h"
#include "scene/scene_loader.h"
#include "test_util.h"

namespace plc::test::consistency {

constexpr int kBlock = 8;

// Per-sample image mean and 8x8 block means (luminance-free: the channel average).
struct BlockMeans {
  std::vector<double> values;  // [0] image, then blocks row by row
};

inline BlockMeans blockMeans(const Image& img) {
  int bw = img.width / kBlock, bh = img.height / kBlock;
  BlockMeans b;
  b.values.assign(size_t(1 + bw * bh), 0.0);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      double v = average(img.at(x, y));
      b.values[0] += v / double(img.width * img.height);
      if (x / kBlock < bw && y / kBlock < bh)
        b.values[size_t(1 + (y / kBlock) * bw + x / kBlock)] += v / (kBlock * kBlock);
    }
  return b;
}

// Mean and standard error of each entry over independent samples.
inline std::vector<MeanSe> summarize(const std::vector<BlockMeans>& samples) {
  std::vector<MeanSe> out;
  for (size_t k = 0; k < samples[0].values.size(); ++k) {
    std::vector<double> v;
    for (const BlockMeans& s : samples) v.push_back(s.values[k]);
    out.push_back(meanAndStandardError(v));
  }
  return out;
}

// A bundled scene at 32x32 pixels.
inline Scene at32(const std::string& file) {
  Scene s = loadScene(sourcePath(file)).scene;
  s.camera.width = s.camera.height = 32;
  return s;
}

// The index of the scene's material called `name`, or -1.
inline int materialIndex(const Scene& s, const std::string& name) {
  for (size_t i = 0; i < s.materials.size(); ++i)
    if (s.materialNames[i] == name) return int(i);
  return -1;
}

// Progressive lightcuts at the sizes the 32x32 scenes of these tests need (2000 VPLs, max
// cut 50, compensation).
inline LightcutsSettings smallLightcuts(uint64_t seed) {
  LightcutsSettings ls;
  ls.vpls = 2000;
  ls.seed = seed;
  ls.maxCut = 50;
  ls.compensate = true;
  return ls;
}

inline std::vector<MeanSe> lightcutsStats(const Scene& scene, const LightcutsSettings& ls, int iterations) {
  Tracer tracer(scene);
  LightcutsRenderer r(scene, tracer, ls);
  std::vector<BlockMeans> samples;
  for (int i = 0; i < iterations; ++i) samples.push_back(blockMeans(r.renderPass(i).image));
  return summarize(samples);
}

inline std::vector<MeanSe> pathStats(const Scene& scene, int spp, int passes, uint64_t seed,
                                     const PathSettings& settings = PathSettings{}) {
  Tracer tracer(scene);
  PathRenderer r(scene, tracer, settings, spp, seed);
  std::vector<BlockMeans> samples;
  for (int i = 0; i < passes; ++i) samples.push_back(blockMeans(r.renderPass(i).image));
  return summarize(samples);
}

struct Agreement {
  double imageZ = 0, worstBlockZ = 0, imageRel = 0, worstBlockRel = 0;
};

inline Agreement compare(const std::vector<MeanSe>& a, const std::vector<MeanSe>& ref) {
  Agreement g;
  for (size_t k = 0; k < a.size(); ++k) {
    double z = (a[k].mean - ref[k].mean) / std::sqrt(a[k].se * a[k].se + ref[k].se * ref[k].se);
    double rel = (a[k].mean - ref[k].mean) / ref[k].mean;
    if (k == 0) {
      g.imageZ = z;
      g.imageRel = rel;
    } else if (std::fabs(z) > std::fabs(g.worstBlockZ)) {
      g.worstBlockZ = z;
      g.worstBlockRel = rel;
    }
  }
  return g;
}

// z-score bounds: 16 blocks, so 4.5 standard errors leave a false alarm rate near 1e-4.
constexpr double kImageZ = 4.0, kBlockZ = 4.5;

inline void expectAgreement(const char* what, const std::vector<MeanSe>& lc, const std::vector<MeanSe>& pt,
                     double maxRelSe = 0.01) {
  Agreement g = compare(lc, pt);
  ::testing::Test::RecordProperty(what, fmt::format("image {:+.4f} (z {:+.2f}), worst block {:+.4f} (z {:+.2f})",
                                                    g.imageRel, g.imageZ, g.worstBlockRel, g.worstBlockZ));
  EXPECT_LT(std::fabs(g.imageZ), kImageZ) << what << ": image mean " << lc[0].mean << " +- " << lc[0].se
                                          << " against the path tracer's " << pt[0].mean << " +- " << pt[0].se;
  EXPECT_LT(std::fabs(g.worstBlockZ), kBlockZ) << what << ": worst 8x8 block off by " << g.worstBlockRel * 100 << "%";
  // Power: the test must resolve errors far smaller than the 16% that diffuse-only VPLs lose.
  EXPECT_LT(lc[0].se, maxRelSe * pt[0].mean) << what;
}

}  // namespace plc::test::consistency
