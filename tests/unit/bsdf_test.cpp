// The BSDF types of material/bsdf.h: Fresnel and microfacet identities, sampling against the
// pdf (chi-square) for every non-delta lobe, and energy (white furnace) where an exact value
// is known.
#include <gtest/gtest.h>

#include <cmath>
#include <fmt/core.h>
#include <vector>

#include "chi_square.h"
#include "core/rng.h"
#include "material/bsdf.h"
#include "material/named.h"
#include "vpl/emission.h"

namespace plc {
namespace {

using test::chiSquareLimit;
using test::chiSquareSphere;

BsdfParams conductor(Microfacet d, float alpha, const char* metal = "Au") {
  BsdfParams p;
  p.type = BsdfType::Conductor;
  p.distribution = d;
  p.alpha = alpha;
  p.ks = rgb(1.f);
  ComplexIor c = *namedConductor(metal);
  p.etaC = c.eta;
  p.kC = c.k;
  p.finalize();
  return p;
}

BsdfParams plastic(Microfacet d, float alpha, RGB kd, bool nonlinear = false, float eta = 1.49f) {
  BsdfParams p;
  p.type = BsdfType::Plastic;
  p.distribution = d;
  p.alpha = alpha;
  p.kd = kd;
  p.ks = rgb(1.f);
  p.eta = eta;
  p.nonlinear = nonlinear;
  p.finalize();
  return p;
}

// Mitsuba's principled non-metal as plc reads it: a GGX coat of alpha roughness^2 over
// Disney's diffuse base of that roughness.
BsdfParams disneyPlastic(float rough, RGB kd, float eta = 1.5f) {
  BsdfParams p = plastic(Microfacet::GGX, rough * rough, kd, false, eta);
  p.disneyRoughness = rough;
  return p;
}

BsdfParams glass(BsdfType type, float eta) {
  BsdfParams p;
  p.type = type;
  p.eta = eta;
  p.ks = rgb(1.f);
  p.kt = rgb(1.f);
  return p;
}

Bsdf makeLocal(const BsdfParams& p, bool front = true) { return Bsdf::make(Vec3f{0, 0, 1}, p, p.kd, front); }

// Directional albedo: integral of f cos over the hemisphere (non-delta lobes) plus the delta
// lobes' expected weight, estimated by sampling: E[weight].
double sampledAlbedo(const Bsdf& b, Vec3f wo, int n, Transport mode = Transport::Radiance) {
  Pcg32 rng = makeRng(21, 4);
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    BsdfSample s;
    float a = rng.next(), u = rng.next(), v = rng.next();
    if (b.sample(wo, a, u, v, s, mode)) sum += double(average(s.weight));
  }
  return sum / n;
}

// The same integral by uniform directions over the hemisphere, from eval alone.
double evaluatedAlbedo(const Bsdf& b, Vec3f wo, int n) {
  Pcg32 rng = makeRng(22, 5);
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    Vec3f w = sampleUniformSphere(rng.next(), rng.next());
    if (w.z <= 0.f) w.z = -w.z;
    sum += double(average(b.eval(wo, w))) * w.z * (2.0 * M_PI);
  }
  return sum / n;
}

TEST(Fresnel, DielectricKnownValues) {
  EXPECT_NEAR(fresnelDielectric(1.f, 1.5f), 0.04f, 1e-6f);  // ((eta-1)/(eta+1))^2
  EXPECT_FLOAT_EQ(fresnelDielectric(0.f, 1.5f), 1.f);        // grazing
  EXPECT_FLOAT_EQ(fresnelDielectric(0.3f, 1.f / 1.5f), 1.f); // total internal reflection (critical cos 0.745)
  float cosT;
  fresnelDielectric(0.6f, 1.33f, cosT);
  // Snell: sin_t = sin_i / eta.
  EXPECT_NEAR(std::sqrt(1 - cosT * cosT), 0.8f / 1.33f, 1e-6f);
}

TEST(Fresnel, ConductorWithoutAbsorptionIsTheDielectric) {
  for (float c = 0.02f; c <= 1.f; c += 0.07f) EXPECT_NEAR(fresnelConductor(c, 1.5f, 0.f), fresnelDielectric(c, 1.5f), 2e-5f) << c;
  // k = 1, eta = 0 (the "none" material): a perfect mirror.
  for (float c = 0.05f; c <= 1.f; c += 0.1f) EXPECT_NEAR(fresnelConductor(c, 0.f, 1.f), 1.f, 1e-6f);
  // Gold at normal incidence: ((eta-1)^2 + k^2) / ((eta+1)^2 + k^2), red above blue.
  ComplexIor au = *namedConductor("Au");
  RGB f = fresnelConductor(1.f, au.eta, au.k);
  float er = au.eta.r, kr = au.k.r;
  EXPECT_NEAR(f.r, ((er - 1) * (er - 1) + kr * kr) / ((er + 1) * (er + 1) + kr * kr), 1e-5f);
  EXPECT_GT(f.r, f.b);
}

TEST(Fresnel, DiffuseReflectanceObeysTheReciprocityRelation) {
  // 1 - Fdr(1/eta) = (1 - Fdr(eta)) / eta^2: the energy balance of a diffuse interface.
  for (float eta : {1.2f, 1.33f, 1.5f, 2.4f})
    EXPECT_NEAR(1 - diffuseFresnelReflectance(1 / eta), (1 - diffuseFresnelReflectance(eta)) / (eta * eta), 2e-4f)
        << eta;
  EXPECT_NEAR(diffuseFresnelReflectance(1.f), 0.f, 1e-6f);
}

// integral D(h) cos dh = 1, and integral D_wo(h) dh = 1 for any wo (Heitz 2014), by
// cosine-distributed h (pdf cos/pi, which keeps sharp lobes sampled near the normal).
template <typename DFn, typename G1Fn>
void expectNormalized(DFn dFn, G1Fn g1Fn, Vec3f wo, uint64_t seed, double tolerance, const std::string& what) {
  Pcg32 rng = makeRng(1, seed);
  const int n = 400000;
  double projected = 0, visible = 0;
  for (int i = 0; i < n; ++i) {
    Vec3f h = sampleCosineHemisphere(rng.next(), rng.next());
    if (h.z <= 0.f) continue;
    float dh = dFn(h);
    projected += dh * h.z / (h.z / M_PI);
    visible += g1Fn(wo, h) * std::max(0.f, dot(wo, h)) * dh / wo.z / (h.z / M_PI);
  }
  EXPECT_NEAR(projected / n, 1.0, tolerance) << what;
  EXPECT_NEAR(visible / n, 1.0, tolerance) << what;
}

TEST(Microfacet, DistributionsAreNormalizedAndVisibleNormalsToo) {
  for (Microfacet d : {Microfacet::GGX, Microfacet::Beckmann})
    for (float alpha : {0.05f, 0.2f, 0.6f, 1.f, 1.8f})
      expectNormalized([&](Vec3f h) { return microfacetD(d, alpha, h); },
                       [&](Vec3f w, Vec3f h) { return microfacetG1(d, alpha, w, h); }, normalize(Vec3f{0.7f, 0.1f, 0.4f}), 2,
                       alpha < 0.1f ? 0.05 : 0.02, fmt::format("{} alpha {}", int(d), alpha));
}

TEST(Microfacet, AnisotropicDistributionsAreNormalizedAndIsotropicAtEqualRoughness) {
  for (Microfacet d : {Microfacet::GGX, Microfacet::Beckmann}) {
    for (Vec3f a : {Vec3f{0.1f, 0.4f, 0}, Vec3f{0.6f, 0.2f, 0}, Vec3f{0.3f, 0.9f, 0}})
      expectNormalized([&](Vec3f h) { return microfacetD(d, a.x, a.y, h); },
                       [&](Vec3f w, Vec3f h) { return microfacetG1(d, a.x, a.y, w, h); }, normalize(Vec3f{0.5f, 0.6f, 0.4f}),
                       3, 0.03, fmt::format("{} {} x {}", int(d), a.x, a.y));
    Pcg32 rng = makeRng(2, 3);
    for (int i = 0; i < 200; ++i) {
      Vec3f w = sampleUniformSphere(rng.next(), rng.next());
      w.z = std::fabs(w.z);
      EXPECT_NEAR(microfacetD(d, 0.3f, 0.3f, w), microfacetD(d, 0.3f, w), 1e-4f * std::max(1.f, microfacetD(d, 0.3f, w)));
      EXPECT_NEAR(microfacetLambda(d, 0.3f, 0.3f, w), microfacetLambda(d, 0.3f, w), 1e-4f);
    }
  }
}

TEST(Microfacet, BoundsHoldOverEveryDirection) {
  for (Microfacet d : {Microfacet::GGX, Microfacet::Beckmann})
    for (float alpha : {0.02f, 0.1f, 0.4f, 0.7f, 1.f, 1.5f, 3.f}) {
      float m = maskingOverCosineBound(d, alpha), dMax = microfacetDBound(d, alpha, 1.f);
      for (float c = 1e-4f; c <= 1.f; c *= 1.05f) {
        Vec3f w{std::sqrt(1 - c * c), 0.f, c};
        EXPECT_LE(microfacetG1(d, alpha, w, Vec3f{0, 0, 1}) / c, m * (1 + 1e-5f)) << int(d) << " " << alpha << " " << c;
        EXPECT_LE(microfacetD(d, alpha, w), dMax * (1 + 1e-5f)) << int(d) << " " << alpha << " " << c;
        // Below a cosine bound, D is at most the bound's value.
        for (float ub : {0.3f, 0.8f, 0.99f}) {
          if (c <= ub) {
            EXPECT_LE(microfacetD(d, alpha, w), microfacetDBound(d, alpha, ub) * (1 + 1e-5f));
          }
        }
      }
    }
}

// Chi-square of every non-delta lobe's sampling against its pdf (delta samples are not
// counted: the pdf leaves them out too, so it integrates to the non-delta probability).
void expectSamplingMatchesPdf(const BsdfParams& p, Vec3f wo, const char* what, bool front = true) {
  Bsdf b = makeLocal(p, front);
  int dof;
  double chi2 = chiSquareSphere(
      [&](Pcg32& r, Vec3f& w) {
        float a = r.next(), u = r.next(), v = r.next();
        BsdfSample s;
        if (!b.sample(wo, a, u, v, s) || s.delta) return false;
        // The weight is f cos / pdf, with the same pdf.
        RGB expect = b.eval(wo, s.wi) * (std::fabs(s.wi.z) / b.pdf(wo, s.wi));
        EXPECT_NEAR(s.weight.g, expect.g, 1e-4f * std::max(1.f, expect.g)) << what;
        w = s.wi;
        return true;
      },
      [&](Vec3f w) { return double(b.pdf(wo, w)); }, 500000, 40, 24, &dof);
  EXPECT_LT(chi2, chiSquareLimit(dof)) << what << " dof " << dof;
  ::testing::Test::RecordProperty(what, fmt::format("chi2 {:.1f}, dof {}, limit {:.1f}", chi2, dof, chiSquareLimit(dof)));
}

TEST(BsdfSampling, RoughConductorMatchesPdfChiSquare) {
  for (Microfacet d : {Microfacet::GGX, Microfacet::Beckmann})
    for (float alpha : {0.12f, 0.35f, 0.9f})
      for (Vec3f wo : {normalize(Vec3f{0.f, 0.f, 1.f}), normalize(Vec3f{0.6f, 0.2f, 0.5f}), normalize(Vec3f{0.9f, 0.f, 0.15f})})
        expectSamplingMatchesPdf(conductor(d, alpha), wo,
                                 (std::string(d == Microfacet::GGX ? "ggx" : "beckmann") + " alpha " + std::to_string(alpha) +
                                  " wo.z " + std::to_string(wo.z)).c_str());
}

TEST(BsdfSampling, PlasticMatchesPdfChiSquare) {
  for (float alpha : {0.f, 0.2f, 0.6f})
    for (Vec3f wo : {normalize(Vec3f{0.1f, 0.f, 1.f}), normalize(Vec3f{0.8f, 0.3f, 0.3f})})
      expectSamplingMatchesPdf(plastic(Microfacet::GGX, alpha, RGB{0.6f, 0.3f, 0.2f}), wo,
                               ("plastic alpha " + std::to_string(alpha)).c_str());
  expectSamplingMatchesPdf(plastic(Microfacet::Beckmann, 0.3f, rgb(0.5f), true), normalize(Vec3f{0.3f, 0.3f, 0.7f}),
                           "beckmann nonlinear plastic");
}

BsdfParams roughDiffuse(float alpha, RGB kd = rgb(1.f)) {
  BsdfParams p;
  p.type = BsdfType::RoughDiffuse;
  p.alpha = alpha;
  p.kd = kd;
  return p;
}

TEST(BsdfSampling, RoughDiffuseMatchesPdfChiSquareAndIsReciprocal) {
  for (float alpha : {0.2f, 0.8f})
    expectSamplingMatchesPdf(roughDiffuse(alpha, rgb(0.6f)), normalize(Vec3f{0.7f, 0.2f, 0.4f}),
                             ("roughdiffuse alpha " + std::to_string(alpha)).c_str());
  Pcg32 rng = makeRng(8, 8);
  Bsdf b = makeLocal(roughDiffuse(0.5f, rgb(0.6f)));
  for (int i = 0; i < 1000; ++i) {
    Vec3f a = sampleCosineHemisphere(rng.next(), rng.next()), c = sampleCosineHemisphere(rng.next(), rng.next());
    EXPECT_NEAR(b.eval(a, c).r, b.eval(c, a).r, 1e-5f);
    // The bound with one direction fixed holds.
    EXPECT_LE(orenNayarShape(0.5f, a, c), orenNayarPeak(0.5f, a.z) * (1 + 1e-5f));
    EXPECT_LE(orenNayarShape(0.5f, a, c), orenNayarPeak(0.5f, c.z) * (1 + 1e-5f));
  }
  // alpha -> 0 is Lambertian.
  Bsdf l = makeLocal(roughDiffuse(1e-4f, rgb(0.6f)));
  EXPECT_NEAR(l.eval(normalize(Vec3f{0.3f, 0.f, 1.f}), normalize(Vec3f{-0.5f, 0.2f, 0.7f})).r, 0.6f / kPi, 1e-5f);
}

TEST(BsdfFurnace, RoughDiffuseIsDarkerThanLambertAtNormalIncidence) {
  // Oren-Nayar's A < 1 at normal incidence (the back-scattering term B vanishes there), and
  // a white surface never reflects more than it receives at the angles a scene uses.
  for (float alpha : {0.2f, 0.5f, 1.f}) {
    Bsdf b = makeLocal(roughDiffuse(alpha));
    double normal = evaluatedAlbedo(b, Vec3f{0, 0, 1}, 400000);
    EXPECT_LT(normal, 1.0) << alpha;
    EXPECT_GT(normal, 0.6) << alpha;
    double oblique = evaluatedAlbedo(b, normalize(Vec3f{1.f, 0.f, 1.f}), 400000);
    EXPECT_LT(oblique, 1.02) << alpha;
    ::testing::Test::RecordProperty(fmt::format("roughdiffuse alpha={}", alpha),
                                    fmt::format("albedo {:.4f} at normal incidence, {:.4f} at 45 degrees", normal, oblique));
  }
}

TEST(BsdfFurnace, SmoothPlasticOfWhiteBaseReflectsEverything) {
  // Linear or not, a white base under a clear coat loses nothing: F + (1 - F) * 1 = 1, the
  // internal bounces summed by the 1 / (1 - Fdr) factor.
  for (bool nonlinear : {false, true})
    for (float eta : {1.33f, 1.49f, 1.8f})
      for (float cz : {1.f, 0.5f, 0.15f}) {
        Vec3f wo{std::sqrt(1 - cz * cz), 0.f, cz};
        Bsdf b = makeLocal(plastic(Microfacet::GGX, 0.f, rgb(1.f), nonlinear, eta));
        double a = sampledAlbedo(b, wo, 400000);
        EXPECT_NEAR(a, 1.0, 0.01) << "nonlinear " << nonlinear << " eta " << eta << " cos " << cz;
        ::testing::Test::RecordProperty(fmt::format("white plastic nonlinear={} eta={} cos={}", nonlinear, eta, cz),
                                        fmt::format("{:.4f}", a));
      }
  // A grey base: F + (1 - F) kd for the linear model.
  Vec3f wo = normalize(Vec3f{0.3f, 0.f, 1.f});
  Bsdf b = makeLocal(plastic(Microfacet::GGX, 0.f, rgb(0.4f), false, 1.5f));
  float f = fresnelDielectric(wo.z, 1.5f);
  EXPECT_NEAR(sampledAlbedo(b, wo, 400000), f + (1 - f) * 0.4, 0.01);
}

TEST(BsdfFurnace, RoughLobesConserveEnergyAndSamplingAgreesWithEval) {
  // A perfect-mirror rough metal (F = 1): the separable Smith model loses some energy at
  // grazing angles and high roughness, never gains. Sampled and evaluated albedos agree.
  for (Microfacet d : {Microfacet::GGX, Microfacet::Beckmann})
    for (float alpha : {0.1f, 0.3f, 0.7f})
      for (float cz : {1.f, 0.6f, 0.2f}) {
        Vec3f wo{std::sqrt(1 - cz * cz), 0.f, cz};
        Bsdf b = makeLocal(conductor(d, alpha, "none"));
        double s = sampledAlbedo(b, wo, 300000), e = evaluatedAlbedo(b, wo, 2000000);
        ::testing::Test::RecordProperty(
            fmt::format("mirror metal {} alpha={} cos={}", d == Microfacet::GGX ? "ggx" : "beckmann", alpha, cz),
            fmt::format("sampled {:.4f}, evaluated {:.4f}", s, e));
        EXPECT_LE(s, 1.0 + 0.005) << int(d) << " " << alpha << " " << cz;
        EXPECT_GT(s, 0.4) << int(d) << " " << alpha << " " << cz;
        if (alpha >= 0.3f) {
          EXPECT_NEAR(s, e, 0.03) << int(d) << " " << alpha << " " << cz;
        }
        if (cz == 1.f) {
          // At normal incidence the albedo is a 1D integral over the microfacet angle:
          // integral of D(h) cos(h) G1(wi) dh with wi at twice h's angle, up to 45 degrees.
          double ref = 0;
          const int steps = 20000;
          for (int k = 0; k < steps; ++k) {
            double th = (k + 0.5) / steps * (M_PI / 4), dth = (M_PI / 4) / steps;
            Vec3f h{float(std::sin(th)), 0.f, float(std::cos(th))};
            Vec3f wi{float(std::sin(2 * th)), 0.f, float(std::cos(2 * th))};
            ref += microfacetD(d, alpha, h) * h.z * microfacetG1(d, alpha, wi, h) * 2 * M_PI * std::sin(th) * dth;
          }
          EXPECT_NEAR(s, ref, 0.005) << int(d) << " " << alpha;
        }
      }
  // Rough plastic with a white base stays at or below 1.
  for (float alpha : {0.1f, 0.5f}) {
    Bsdf b = makeLocal(plastic(Microfacet::GGX, alpha, rgb(1.f)));
    double a = sampledAlbedo(b, normalize(Vec3f{0.5f, 0.f, 0.8f}), 300000);
    EXPECT_LE(a, 1.01) << alpha;
    EXPECT_GT(a, 0.9) << alpha;
  }
}

TEST(BsdfFurnace, GlassConservesImportanceAndScalesRadiance) {
  for (BsdfType t : {BsdfType::Dielectric, BsdfType::ThinDielectric})
    for (bool front : {true, false})
      for (float cz : {1.f, 0.5f, 0.1f}) {
        Vec3f wo{std::sqrt(1 - cz * cz), 0.f, cz};
        Bsdf b = makeLocal(glass(t, 1.5f), front);
        // Importance: reflection plus transmission is all of it.
        EXPECT_NEAR(sampledAlbedo(b, wo, 200000, Transport::Importance), 1.0, 1e-6);
        // Radiance entering a denser medium is compressed into a smaller solid angle.
        double rad = sampledAlbedo(b, wo, 200000, Transport::Radiance);
        if (t == BsdfType::ThinDielectric) {
          EXPECT_NEAR(rad, 1.0, 1e-6);
        } else if (front) {
          EXPECT_LT(rad, 1.0);
        }
      }
  // Refraction obeys Snell's law, and the sheet passes light straight through.
  Bsdf g = makeLocal(glass(BsdfType::Dielectric, 1.5f));
  Vec3f wo = normalize(Vec3f{0.6f, 0.f, 0.8f});
  for (float u = 0.f; u < 1.f; u += 0.01f) {
    BsdfSample s;
    ASSERT_TRUE(g.sample(wo, u, 0.5f, 0.5f, s));
    EXPECT_TRUE(s.delta);
    if (s.wi.z < 0.f) {
      EXPECT_NEAR(std::sqrt(1 - s.wi.z * s.wi.z) * 1.5f, 0.6f, 1e-5f);
      EXPECT_LT(s.wi.x, 0.f);  // to the other side of the normal
    }
  }
  Bsdf thin = makeLocal(glass(BsdfType::ThinDielectric, 1.5f));
  BsdfSample s;
  ASSERT_TRUE(thin.sample(wo, 0.999f, 0.f, 0.f, s));
  EXPECT_NEAR(dot(s.wi, -wo), 1.f, 1e-6f);
  // The delta types are invisible to eval and pdf.
  EXPECT_TRUE(isBlack(g.eval(wo, Vec3f{0, 0, 1})));
  EXPECT_EQ(g.pdf(wo, Vec3f{0, 0, 1}), 0.f);
}

BsdfParams roughGlass(Microfacet d, float alpha, float eta = 1.5f) {
  BsdfParams p = glass(BsdfType::RoughDielectric, eta);
  p.distribution = d;
  p.alpha = alpha;
  return p;
}

// The integral of f |cos| over the whole sphere (reflection and transmission), from eval alone.
double evaluatedSphereAlbedo(const Bsdf& b, Vec3f wo, int n) {
  Pcg32 rng = makeRng(23, 6);
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    Vec3f w = sampleUniformSphere(rng.next(), rng.next());
    sum += double(average(b.eval(wo, w))) * std::fabs(w.z) * (4.0 * M_PI);
  }
  return sum / n;
}

TEST(BsdfSampling, RoughDielectricMatchesPdfChiSquare) {
  // Both lobes over the whole sphere, entering (eta 1.5) and leaving (1/1.5: total internal
  // reflection beyond the critical angle). Not at normal incidence: the refracted lobe is then
  // a few degrees about the pole, inside one sub-cell of the expected counts' integration.
  for (Microfacet d : {Microfacet::GGX, Microfacet::Beckmann})
    for (float alpha : {0.3f})
      for (Vec3f wo : {d == Microfacet::GGX ? normalize(Vec3f{0.5f, 0.f, 0.5f}) : normalize(Vec3f{0.8f, 0.2f, 0.35f})})
        for (bool front : {true, false})
          expectSamplingMatchesPdf(roughGlass(d, alpha), wo,
                                   fmt::format("rough glass {} alpha {} wo.z {:.2f} {}", d == Microfacet::GGX ? "ggx" : "beckmann",
                                               alpha, wo.z, front ? "entering" : "leaving")
                                       .c_str(),
                                   front);
}

TEST(BsdfFurnace, RoughGlassConservesImportanceAgreesWithEvalAndIsReciprocal) {
  for (Microfacet d : {Microfacet::GGX, Microfacet::Beckmann})
    for (float alpha : {0.05f, 0.3f, 0.7f})
      for (bool front : {true, false})
        for (float cz : {1.f, 0.5f}) {
          Vec3f wo{std::sqrt(1 - cz * cz), 0.f, cz};
          Bsdf b = makeLocal(roughGlass(d, alpha), front);
          // Importance is conserved but for the single-scattering model's loss (the light that
          // the masking term removes), which grows with roughness.
          double imp = sampledAlbedo(b, wo, 100000, Transport::Importance);
          double rad = sampledAlbedo(b, wo, 100000, Transport::Radiance);
          double ev = alpha == 0.3f ? evaluatedSphereAlbedo(b, wo, 600000) : 0.0;
          ::testing::Test::RecordProperty(
              fmt::format("rough glass {} alpha={} {} cos={}", d == Microfacet::GGX ? "ggx" : "beckmann", alpha,
                          front ? "entering" : "leaving", cz),
              fmt::format("importance {:.4f}, radiance sampled {:.4f}, evaluated {:.4f}", imp, rad, ev));
          EXPECT_LE(imp, 1.0 + 0.005);
          EXPECT_GT(imp, alpha < 0.1f ? 0.99 : 0.5);
          if (d == Microfacet::Beckmann && alpha <= 0.3f && cz == 1.f) {
            EXPECT_GT(imp, 0.995);  // its short tail: hardly a microfacet steep enough to lose light
          }
          if (alpha == 0.3f) {
            EXPECT_NEAR(rad, ev, 0.02 * std::max(1.0, rad));
          }
        }
  // Nearly smooth, it is the smooth glass: the reflected share F(cos) and the refracted
  // radiance (1 - F) / eta^2 entering, (1 - F) eta^2 leaving.
  for (bool front : {true, false}) {
    Vec3f wo = normalize(Vec3f{0.3f, 0.f, 1.f});
    Bsdf b = makeLocal(roughGlass(Microfacet::GGX, 0.002f), front);
    float eta = front ? 1.5f : 1.f / 1.5f, f = fresnelDielectric(wo.z, eta);
    Pcg32 rng = makeRng(31, 2);
    double refl = 0, trans = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
      BsdfSample s;
      if (!b.sample(wo, rng.next(), rng.next(), rng.next(), s)) continue;
      (s.wi.z > 0.f ? refl : trans) += double(average(s.weight)) / n;
    }
    EXPECT_NEAR(refl, f, 0.005) << front;
    EXPECT_NEAR(trans, (1 - f) / (eta * eta), 0.005 * (1 - f) / (eta * eta)) << front;
  }
  // Generalized reciprocity of the radiance BSDF: f(wo <- wi) / eta_o^2 = f(wi <- wo) / eta_i^2,
  // with wo outside (index 1) and wi inside (1.5): from the inside, the same pair is 2.25 times
  // brighter. Reflection on either side is symmetric.
  Pcg32 rng = makeRng(32, 3);
  Bsdf outside = makeLocal(roughGlass(Microfacet::Beckmann, 0.4f), true);
  Bsdf inside = Bsdf::make(Vec3f{0, 0, -1}, roughGlass(Microfacet::Beckmann, 0.4f), RGB{}, false);
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    Vec3f a = sampleCosineHemisphere(rng.next(), rng.next()), c = sampleCosineHemisphere(rng.next(), rng.next());
    Vec3f below{c.x, c.y, -c.z};
    float out = outside.eval(a, below).g, in = inside.eval(below, a).g;
    if (out > 1e-3f) {
      EXPECT_NEAR(in / out, 2.25f, 2.25f * 1e-3f);
      ++checked;
    }
    EXPECT_NEAR(outside.eval(a, c).g, outside.eval(c, a).g, 1e-4f * std::max(1.f, outside.eval(a, c).g));
  }
  EXPECT_GT(checked, 200);
  // It is a pass-through surface of the VPL integrators that transmits.
  EXPECT_TRUE(outside.passThrough() && outside.transmits() && !outside.isDelta());
  EXPECT_TRUE(outside.accepts(Vec3f{0, 0, -1}, Vec3f{0, 0, 1}));
  // Only where the geometric and the shading normal agree on the side (eval's reflection or
  // refraction): below the tilted geometric normal but above the shading one, not at all.
  Vec3f ng = normalize(Vec3f{0.5f, 0.f, 1.f}), wi = normalize(Vec3f{-1.f, 0.f, 0.1f});
  ASSERT_TRUE(dot(wi, ng) < 0.f && wi.z > 0.f);
  EXPECT_FALSE(outside.accepts(wi, ng));
  EXPECT_FALSE(outside.accepts(Vec3f{0.99f, 0.f, -0.1411f}, ng));  // above ng, below the shading normal
  EXPECT_FALSE(makeLocal(conductor(Microfacet::GGX, 0.3f)).accepts(Vec3f{0, 0, -1}, Vec3f{0, 0, 1}));
}

// Anisotropic roughness (Mitsuba's alphaU along dp/du, alphaV along dp/dv): sampling matches
// the pdf for conductors, plastic and rough glass; the lobe follows the tangent; and the VPL
// integrators pass such surfaces through.
TEST(BsdfSampling, AnisotropicLobesMatchPdfChiSquareAndFollowTheTangent) {
  for (Microfacet d : {Microfacet::GGX, Microfacet::Beckmann}) {
    BsdfParams metal = conductor(d, 0.1f);
    metal.alphaV = 0.45f;
    BsdfParams coat = plastic(d, 0.4f, RGB{0.3f, 0.4f, 0.5f});
    coat.alphaV = 0.15f;
    BsdfParams frosted = roughGlass(d, 0.2f);
    frosted.alphaV = 0.5f;
    for (Vec3f wo : {d == Microfacet::GGX ? normalize(Vec3f{0.5f, 0.3f, 0.5f}) : normalize(Vec3f{-0.2f, 0.8f, 0.35f})}) {
      const char* name = d == Microfacet::GGX ? "ggx" : "beckmann";
      expectSamplingMatchesPdf(metal, wo, fmt::format("anisotropic metal {} wo.z {:.2f}", name, wo.z).c_str());
      expectSamplingMatchesPdf(coat, wo, fmt::format("anisotropic plastic {} wo.z {:.2f}", name, wo.z).c_str());
      expectSamplingMatchesPdf(frosted, wo, fmt::format("anisotropic rough glass {} wo.z {:.2f}", name, wo.z).c_str(), false);
    }
  }
  // The tangent sets the frame: with alphaV > alphaU the lobe is wider along dp/dv.
  BsdfParams metal = conductor(Microfacet::GGX, 0.05f);
  metal.alphaV = 0.4f;
  Vec3f n{0, 0, 1}, dpdu{1, 1, 0.3f};  // not yet orthogonal to n
  Bsdf b = Bsdf::make(n, metal, RGB{}, true, &dpdu);
  ASSERT_TRUE(b.anisotropic());
  EXPECT_NEAR(dot(b.frame.s, normalize(Vec3f{1, 1, 0})), 1.f, 1e-5f);
  EXPECT_NEAR(dot(b.frame.t, b.frame.s), 0.f, 1e-6f);
  Vec3f wo{0, 0, 1};
  auto tilted = [&](Vec3f axis) { return normalize(n + axis * 0.3f); };
  float alongU = b.eval(wo, tilted(b.frame.s)).g, alongV = b.eval(wo, tilted(b.frame.t)).g;
  EXPECT_GT(alongV, 20.f * alongU);
  EXPECT_TRUE(b.passThrough() && !b.splitsCoat());
  EXPECT_TRUE(hasSpecularLobe(metal));
  // Equal roughnesses are isotropic, bit for bit.
  BsdfParams same = conductor(Microfacet::GGX, 0.3f);
  same.alphaV = 0.3f;
  Bsdf iso = Bsdf::make(n, same, RGB{}, true, &dpdu), plain = makeLocal(conductor(Microfacet::GGX, 0.3f));
  EXPECT_FALSE(iso.anisotropic());
  Vec3f wi = normalize(Vec3f{0.2f, -0.4f, 0.8f});
  EXPECT_EQ(iso.eval(wo, wi).g, plain.eval(wo, wi).g);
}

TEST(BsdfFurnace, SmoothConductorIsAMirrorOfFresnelReflectance) {
  Bsdf b = makeLocal(conductor(Microfacet::GGX, 0.f, "Cu"));
  Vec3f wo = normalize(Vec3f{0.4f, 0.3f, 0.6f});
  BsdfSample s;
  ASSERT_TRUE(b.sample(wo, 0.3f, 0.2f, 0.9f, s));
  EXPECT_TRUE(s.delta);
  EXPECT_NEAR(length(s.wi - reflect(wo, Vec3f{0, 0, 1})), 0.f, 1e-6f);
  ComplexIor cu = *namedConductor("Cu");
  EXPECT_NEAR(s.weight.r, fresnelConductor(wo.z, cu.eta.r, cu.k.r), 1e-6f);
  EXPECT_TRUE(isBlack(b.eval(wo, s.wi)));
}

// The Disney base is Mitsuba 3's principled (metallic 0, no tint, sheen or clearcoat),
// written out here apart from plc's code: its coat F D G1 G1 / (4 cos_i) and Disney's diffuse
// base/pi ((1 - F_i/2)(1 - F_o/2) + R (F_i + F_o + F_i F_o (R - 1))) integrate to the albedo
// of plc's BSDF at three angles, by evaluation and by sampling alike.
TEST(BsdfFurnace, DisneyBaseIsMitsubasPrincipled) {
  auto schlick = [](double c) { return std::pow(1.0 - c, 5.0); };
  auto fresnel = [](double ci, double eta) {
    double s2 = (1 - ci * ci) / (eta * eta);
    if (s2 >= 1) return 1.0;
    double ct = std::sqrt(1 - s2), rs = (ci - eta * ct) / (ci + eta * ct), rp = (eta * ci - ct) / (eta * ci + ct);
    return 0.5 * (rs * rs + rp * rp);
  };
  for (auto [rough, base] : {std::pair{0.5, 0.8}, std::pair{0.8, 0.5}}) {
    const double a = rough * rough;
    auto g1 = [&](double c) { return 2.0 / (1.0 + std::sqrt(1.0 + a * a * (1 - c * c) / (c * c))); };
    auto principled = [&](Vec3f wi, Vec3f wo) {  // Mitsuba's eval: f cos_o
      Vec3f h = normalize(wi + wo);
      double c = h.z, t = c * c * (a * a - 1) + 1, d = a * a / (M_PI * t * t);
      double spec = fresnel(dot(wi, h), 1.5) * d * g1(wi.z) * g1(wo.z) / (4 * wi.z);
      double fo = schlick(wo.z), fi = schlick(wi.z), cd = dot(h, wo), rr = 2 * rough * cd * cd;
      return spec + wo.z * base / M_PI * ((1 - 0.5 * fi) * (1 - 0.5 * fo) + rr * (fo + fi + fo * fi * (rr - 1)));
    };
    Bsdf b = makeLocal(disneyPlastic(float(rough), rgb(float(base))));
    Pcg32 pairs = makeRng(29, 3);  // f itself, at random pairs of directions
    for (int i = 0; i < 1000; ++i) {
      Vec3f wo = sampleCosineHemisphere(pairs.next(), pairs.next()), wi = sampleCosineHemisphere(pairs.next(), pairs.next());
      if (!(wo.z > 1e-3f && wi.z > 1e-3f)) continue;
      const double want = principled(wo, wi) / wi.z;
      EXPECT_NEAR(b.eval(wo, wi).g, want, 1e-4 * std::max(1.0, want)) << wo.z << " " << wi.z;
    }
    for (float c : {1.f, 0.7f, 0.3f}) {
      Vec3f wo{std::sqrt(1.f - c * c), 0.f, c};
      Pcg32 rng = makeRng(23, 7);
      const int n = 400000;
      double ref = 0;
      for (int i = 0; i < n; ++i) {
        Vec3f w = sampleUniformSphere(rng.next(), rng.next());
        if (w.z < 0.f) w.z = -w.z;
        if (w.z > 0.f) ref += principled(wo, w) * 2 * M_PI;
      }
      ref /= n;
      const double ev = evaluatedAlbedo(b, wo, n), sa = sampledAlbedo(b, wo, n);
      EXPECT_NEAR(ev, ref, 0.01 * ref) << "roughness " << rough << " cos " << c;
      EXPECT_NEAR(sa, ref, 0.01 * ref) << "roughness " << rough << " cos " << c;
    }
  }
}

// A glossy VPL's lobe reproduces the BSDF exactly: power * lobe(w) = f(wIn, w) (times the
// flux and adjoint the generator multiplies in), and the lobe stays at or below 1.
TEST(BsdfEmission, NonPhongVplLobesAreTheBsdfAndAtMostOne) {
  Pcg32 rng = makeRng(9, 9);
  std::vector<BsdfParams> params = {conductor(Microfacet::GGX, 0.2f), conductor(Microfacet::Beckmann, 0.5f, "Al"),
                                    plastic(Microfacet::GGX, 0.15f, RGB{0.5f, 0.2f, 0.1f}),
                                    plastic(Microfacet::Beckmann, 0.f, rgb(0.7f), true), conductor(Microfacet::GGX, 1.4f),
                                    roughDiffuse(0.6f, RGB{0.6f, 0.5f, 0.3f}), disneyPlastic(0.5f, RGB{0.8f, 0.6f, 0.2f}),
                                    disneyPlastic(1.f, rgb(0.9f)), disneyPlastic(0.f, rgb(0.5f))};
  for (uint32_t m = 0; m < params.size(); ++m) {
    Bsdf b = makeLocal(params[m]);
    for (int i = 0; i < 2000; ++i) {
      Vec3f wIn = sampleCosineHemisphere(rng.next(), rng.next()), w = sampleCosineHemisphere(rng.next(), rng.next());
      RGB sum{};
      GlossyVpl v{};
      v.n = Vec3f{0, 0, 1};
      v.axis = wIn;
      auto addLobe = [&](RGB scale, EmissionLobe kind) {
        v.power = scale;
        v.lobe = packLobe(kind, m);
        RGB l = glossyVplLobe(v, params.data(), w);
        EXPECT_LE(maxComponent(l), 1.f + 1e-5f) << "material " << m << " lobe " << int(kind);
        sum += v.power * l;
      };
      if (params[m].type == BsdfType::RoughDiffuse) addLobe(orenNayarEmissionScale(b, wIn), EmissionLobe::OrenNayar);
      if (params[m].type == BsdfType::Plastic) addLobe(plasticBaseEmissionScale(b, wIn), EmissionLobe::PlasticBase);
      if (!b.smooth() && params[m].type != BsdfType::RoughDiffuse)
        addLobe(microfacetEmissionScale(b, wIn), EmissionLobe::Microfacet);
      RGB f = b.eval(wIn, w);
      EXPECT_NEAR(sum.r, f.r, 2e-4f * std::max(1.f, f.r)) << "material " << m;
      EXPECT_NEAR(sum.b, f.b, 2e-4f * std::max(1.f, f.b)) << "material " << m;
    }
  }
}

}  // namespace
}  // namespace plc
