#pragma once
// Lightcuts over VPLs, one iteration per pass: a fresh VPL set and fresh trees (built,
// used, freed whole), every pixel shaded by its lightcut. With bruteForce, every VPL of the
// same set is evaluated instead (the `vpl` integrator, the cut's ground truth).
#include <cstdint>
#include <vector>

#include "accel/tracer.h"
#include "lightcuts/clamp_schedule.h"
#include "lightcuts/lightcut.h"
#include "render/adaptive.h"
#include "render/direct_light.h"
#include "render/pass_renderer.h"
#include "scene/scene.h"

namespace plc {

struct LightcutsSettings {
  size_t vpls = 100000;
  float errorRatio = 0.02f;
  int maxCut = 1000;
  float clamp = 0.f;  // b_1, the first iteration's bound on the geometry term; 0: defaultClamp(scene, ...)
  float alpha = 2.f / 3.f;  // clamping relaxation b_i = b_1 i^alpha (0: none)
  bool bruteForce = false;
  int spp = 1;
  uint64_t seed = 0;
  // The AOV image, if any: each pixel's mean cut size, or its camera samples.
  enum class Aov { None, CutSize, Samples } aov = Aov::None;
  // Every pass reuses the VPL set of pass 0 and only rebuilds the trees with fresh
  // representatives: the mean over passes then converges to the brute-force image of that
  // one set (how the tests check that lightcuts is unbiased).
  bool sameVplSet = false;
  bool independentShadingReps = true;  // false: Walter 2005's shading by the cut's own representatives
  // Mixed into the trees' seed only: independent trees over the same VPLs and camera rays
  // (how the benchmark averages lightcut error over trees).
  uint64_t treeSalt = 0;
  int pixelStride = 1;  // > 1: only pixels with x and y multiples of it (benchmarks); others black
  // Clamping compensation (Kollig & Keller 2004; docs/lightcuts.md): at every shading point
  // one BSDF-sampled ray recovers, without bias, what the clamp removed, recursively.
  bool compensate = false;
  int compensationDepth = 16;  // nested compensation vertices at most (Russian roulette ends most sooner)
  int nestedMaxCut = 1000;     // the largest cut at a compensation vertex; 0: path-trace the light there
  // Compensation rays per camera sample (at the camera's shading point; deeper vertices one):
  // the near field's light, which the clamp leaves to them, is most of the noise where
  // surfaces face each other closely, and a ray costs less than a camera sample.
  int compensationSamples = 1;
  // The direct light of area lights and the environment: VPLs in the lightcut (Walter 2005),
  // or sampled at every shading point (next-event estimation with MIS, render/direct_light.h),
  // the VPLs then carrying indirect light only. Point and directional lights are exact VPLs
  // either way.
  enum class Direct { Vpl, Sample } direct = Direct::Vpl;
  int directSamples = 1;  // light and BSDF sample pairs per shading point (Direct::Sample)
  // Lightcuts per pixel per iteration: of the spp camera samples, this many (at random among
  // the surface hits, each weighted by hits / cuts) get a lightcut; every sample gets its
  // emission, its compensation and, with Direct::Sample, its direct light. Unbiased: many
  // samples for the edges, the direct light and the near field, few cuts. 0: every sample.
  int cutSamples = 0;
  // Cut sharing: the image in blocks of cutShare x cutShare pixels, where the first lightcut
  // chosen in a block is shaded, not chosen again, at the block's other camera cuts whose
  // shading point is like its own (the same BSDF type, normals within about 25 degrees, and
  // within 5% of the camera distance) and where none of its glossy clusters is bounded above
  // twice the largest bound it left unrefined. Unbiased (shadeCut() in lightcut.h): what
  // differs is the cost, a cut's shading without its selection (the bounds and the
  // refinement's rays), and a little variance. 1: every cut chosen where it is shaded. Only
  // with independentShadingReps (otherwise 1).
  int cutShare = 2;
  // Emission samples: in the pixels where what the camera sees directly of emitters and the
  // sky changes, its edges (and their neighbours; found once per render by a ray through every
  // pixel corner), this many more camera rays per pixel per iteration, stratified over the
  // pixel, that count only what they see directly: its emission, or the sky. A visible light's edges then get many
  // samples for the price of camera rays, not of shaded samples. The pixel's directly seen
  // light is the mean over these and its spp camera samples, what those reflect the mean
  // over the spp: unbiased (docs/lightcuts.md). 0: none. -1 (the default): as many as the
  // image's camera samples over the marked pixels, at most kAutoEmissionSamples, so that
  // they cost at most about one camera ray per camera sample where much of the view is sky.
  static constexpr int kAutoEmissionSamples = 64;
  int emissionSamples = -1;
  // Adaptive camera samples (render/adaptive.h): the first iteration, with spp samples in
  // every pixel, is also a pilot that measures each pixel's variance of one camera sample
  // (its own light; its cut too where every sample gets one), its rays and its brightness;
  // every later iteration gives pixel p n_p camera samples, n_p proportional to the sample's
  // standard deviation over the square roots of its cost and of the pixel's brightness,
  // between spp / 2 (at least 1) and 8 spp, spp on average by cost. The counts depend on
  // iteration 0 alone, so each later iteration is unbiased given them and none depends on
  // another; a renderer whose first pass is a later one (a resumed render, an MPI rank)
  // renders iteration 0 first for the same counts. At spp 1 nothing can move (no pixel can
  // take fewer): off.
  bool adaptive = false;
  // Where sppCanBeChosen (render/adaptive.h): spp is only the first two iterations' mean
  // count; from iteration 2 on the mean is chosen from them (chooseSpp in render/adaptive.h),
  // between kAutoSppMin and kAutoSppMax, where the error at equal time is least: more samples
  // where their own light is the noise, fewer where the cut's is. The counts depend on
  // iterations 0 and 1 alone; a renderer whose first pass is a later one renders both first.
  bool autoSpp = false;
  static constexpr int kAutoSppMin = 4;
  static constexpr int kAutoSppMax = 64;
  // With autoSpp and compensate: compensationSamples is chosen with the mean count (Kc in
  // chooseSpp) between 1 and kAutoCompensationMax, from the pilot's measure of the variance
  // that a second compensation ray at a camera sample's shading point averages away and of
  // that ray's rays. Iterations 0 and 1 trace kAutoCompensationPilot rays there.
  bool autoCompensationSamples = false;
  static constexpr int kAutoCompensationPilot = 2;
  static constexpr int kAutoCompensationMax = 8;
  // The cut's clusters of glossy VPLs shaded by a light drawn at each shading point
  // (lightcut.h, detail::sampleClusterLight: down the tree by the children's error bounds),
  // not by the build-time shadingRep; off: the build-time representative.
  bool sampledReps = false;
};

struct IterationStats {
  size_t vplsByKind[kLightKinds] = {0, 0, 0, 0};
  size_t vpls() const { return vplsByKind[0] + vplsByKind[1] + vplsByKind[2] + vplsByKind[3]; }
  size_t indirectVpls = 0;
  double vplSeconds = 0, buildSeconds = 0, renderSeconds = 0;
  size_t treeBytes = 0;
  double meanCut = 0;
  int maxCut = 0;
  uint64_t shadowRays = 0;
  float clamp = 0;
  // Clamping compensation: gather rays traced, and those that found the clamp active at
  // their hit (each shaded there by a lightcut), and the shadow rays of those lightcuts
  // (included in shadowRays).
  uint64_t compensationRays = 0, compensationHits = 0, compensationShadowRays = 0;
  uint64_t directRays = 0;  // sampled direct light: light and BSDF rays
  uint64_t emissionRays = 0;    // emission samples' camera rays
  // Path-traced gathers: the rays of the paths that a camera sample's shading point sends
  // through delta and very glossy bounces.
  uint64_t gatherPathRays = 0;
  uint64_t emissionPixels = 0;  // pixels that take emission samples
  // Adaptive: iteration 0 rendered again as the pilot, where a renderer's first pass is a
  // later one (in that pass's time), and with autoSpp iteration 1 too.
  double pilotSeconds = 0;
  // With autoSpp: the mean camera samples per pixel chosen from iterations 0 and 1, in the
  // iterations that render at it (0 in others).
  int chosenSpp = 0;
  // With autoCompensationSamples too: the compensation rays chosen with it (0 in others).
  int chosenCompensationSamples = 0;

  // Running totals over iterations (--stats, and a block of passes under MPI): counts and
  // times add up, the cut's mean is averaged over iterations (`it` stands for `count` of them,
  // `total` counting those and all added before), its maximum kept; VPL counts, tree bytes and
  // the clamp are the latest iteration's.
  void add(const IterationStats& it, int count, int total) {
    for (int k = 0; k < kLightKinds; ++k) vplsByKind[k] = it.vplsByKind[k];
    indirectVpls = it.indirectVpls;
    vplSeconds += it.vplSeconds;
    buildSeconds += it.buildSeconds;
    renderSeconds += it.renderSeconds;
    treeBytes = it.treeBytes;
    meanCut += (it.meanCut - meanCut) * count / total;
    maxCut = maxCut > it.maxCut ? maxCut : it.maxCut;
    shadowRays += it.shadowRays;
    compensationRays += it.compensationRays;
    compensationHits += it.compensationHits;
    compensationShadowRays += it.compensationShadowRays;
    directRays += it.directRays;
    emissionRays += it.emissionRays;
    gatherPathRays += it.gatherPathRays;
    emissionPixels = it.emissionPixels;
    pilotSeconds += it.pilotSeconds;
    clamp = it.clamp;
    if (it.chosenSpp > 0) chosenSpp = it.chosenSpp;
    if (it.chosenCompensationSamples > 0) chosenCompensationSamples = it.chosenCompensationSamples;
  }
};

// The scene-scale default clamp: b = 1 / (0.01 D)^2, D the diagonal of the (2%-98%
// percentile) box of what the camera sees: a VPL counts as if it were no closer than 1% of
// the visible scene (for a receiver and light facing each other). 5% lost 21% of the blinds
// scene's energy (its slats are 4 cm apart); 1% loses 9% at the first iteration.
// With path-traced compensation (compensate, nestedMaxCut 0) the clamp loses nothing: what it
// removes, the paths bring back, never clamped. There b = 1 / (kPathCompensatedClampDistance
// D)^2: the near field, where a cluster's representative close to the receiver makes a spike
// of up to the cluster's power times b, goes to the paths (docs/lightcuts.md, "Default
// settings"; on the classroom 0.070 -> 0.044 RMS at equal time).
constexpr float kClampDistance = 0.01f;
constexpr float kPathCompensatedClampDistance = 0.1f;
float defaultClamp(const Scene& scene, const Tracer& tracer, float distance = kClampDistance);

// Peak bytes one VPL takes during an iteration (generation, then the tree: 40-byte VPL, or
// 60-byte glossy VPL, plus the 64-byte node), with a margin for the generator's overshoot of
// its target count. Budgeted at the glossy size.
constexpr double kPeakBytesPerVpl = 1.1 * double(sizeof(GlossyVpl) + sizeof(LightTreeNode));
// The same for a scene with surfaces whose BSDF parameters vary per point (glTF's
// metallic-roughness textures): a glossy VPL there may carry its own (VplSet::ownParams),
// budgeted twice for the generator's per-chunk copies.
double peakBytesPerVpl(const Scene& scene);

// Bytes of the per-iteration and film buffers of a width x height render.
// autoSpp: with the cut parts of the two iterations the count is chosen from; autoComp: with
// the pilot's compensation measurements (autoCompensationSamples).
size_t renderBufferBytes(int width, int height, int maxCut, bool aov, int threads, bool autoSpp = false,
                         bool autoComp = false);

class LightcutsRenderer : public PassRenderer {
 public:
  LightcutsRenderer(const Scene& scene, const Tracer& tracer, LightcutsSettings settings);
  PassResult renderPass(int index) override;
  std::string name() const override { return m_settings.bruteForce ? "vpl" : "lightcuts"; }

  const IterationStats& lastStats() const { return m_last; }
  const LightcutsSettings& settings() const { return m_settings; }
  // The last pass's AOV image (settings().aov); empty without one.
  const Image& aovImage() const { return m_aov; }
  // Per pixel (row-major), whether it takes emission samples; empty where none does.
  const std::vector<uint8_t>& emissionPixelMask() const { return m_seesEmission; }
  // Per pixel (row-major), its camera samples per iteration with adaptive; empty before the
  // first iteration or without it.
  const std::vector<uint16_t>& pixelSamples() const { return m_pixelSpp; }
  // b_1 and the schedule in use.
  float clamp() const { return m_schedule.b1; }
  const ClampSchedule& schedule() const { return m_schedule; }

 private:
  const Scene& m_scene;
  const Tracer& m_tracer;
  LightcutsSettings m_settings;
  ClampSchedule m_schedule;
  DirectLighting m_direct;
  bool m_specular = false;  // some material has a delta or very glossy lobe
  IterationStats m_last;
  Image m_aov;
  // Per pixel: an edge of what the camera sees directly of emitters and the sky is in it or
  // beside it (emissionSamples). Empty, with the two counts 0, where no pixel takes them.
  std::vector<uint8_t> m_seesEmission;
  uint64_t m_emissionPixels = 0;
  int m_emissionSamples = 0;  // per marked pixel per iteration
  std::vector<uint16_t> m_pixelSpp;  // adaptive: per pixel; empty: spp everywhere
  // autoSpp: the pilot's measurements, kept until iteration 1 has given the cuts once more;
  // then the choice (its spp 0 before).
  std::vector<PilotPixel> m_pilot;
  std::vector<CutPilot> m_firstCuts;
  std::vector<CompPilot> m_compPilot;  // with autoCompensationSamples
  SppChoice m_sppChoice;
  // Whether the mean count is chosen (autoSpp where it applies), whether the compensation rays
  // are chosen with it (autoCompensationSamples where it applies), and the compensation rays at
  // a camera sample's shading point in iteration `index`.
  bool choosesSpp() const;
  bool choosesCompensation() const;
  int compensationSamplesAt(int index) const;
  void findEmissionPixels();
  // One iteration; with pilot non-null, with spp samples everywhere and pilot[pixel] filled.
  // pilot: iteration 0's measurements (adaptive); cuts: each pixel's cut part (autoSpp's
  // iterations 0 and 1); comp: each pixel's compensation measurements (the pilot's, with
  // choosesCompensation).
  PassResult iterate(int index, PilotPixel* pilot, CutPilot* cuts = nullptr, CompPilot* comp = nullptr);
};

}  // namespace plc
