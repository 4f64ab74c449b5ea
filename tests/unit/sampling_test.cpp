// Sampling routines and the BSDF: pdfs integrate to one and match sample histograms
// (chi-square), and the Phong lobe conserves energy.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/rng.h"
#include "core/sampling.h"
#include "chi_square.h"
#include "scene/material.h"

namespace plc {
namespace {

using test::chiSquareLimit;
using test::chiSquareSphere;

TEST(Sampling, CosineHemisphereMatchesPdf) {
  int dof;
  double chi2 = chiSquareSphere(
      [](Pcg32& r, Vec3f& w) {
        w = sampleCosineHemisphere(r.next(), r.next());
        return true;
      },
      [](Vec3f w) { return cosineHemispherePdf(w.z); }, 400000, 20, 20, &dof);
  EXPECT_LT(chi2, chiSquareLimit(dof)) << "dof " << dof;
}

TEST(Sampling, UniformSphereMatchesPdf) {
  int dof;
  double chi2 = chiSquareSphere(
      [](Pcg32& r, Vec3f& w) {
        w = sampleUniformSphere(r.next(), r.next());
        return true;
      },
      [](Vec3f) { return double(kInv4Pi); }, 400000, 20, 20, &dof);
  EXPECT_LT(chi2, chiSquareLimit(dof));
}

TEST(Sampling, PhongLobeMatchesPdf) {
  for (float ns : {1.f, 10.f, 90.f}) {
    int dof;
    double chi2 = chiSquareSphere(
        [ns](Pcg32& r, Vec3f& w) {
          w = samplePhongLobe(r.next(), r.next(), ns);
          return true;
        },
        [ns](Vec3f w) { return double(phongLobePdf(w.z, ns)); }, 400000, 40, 10, &dof);
    EXPECT_LT(chi2, chiSquareLimit(dof)) << "Ns " << ns;
  }
}

TEST(Sampling, BsdfSamplingMatchesItsPdf) {
  Vec3f n = normalize(Vec3f{0.f, 0.f, 1.f});
  Vec3f wo = normalize(Vec3f{0.5f, 0.2f, 0.6f});
  Bsdf bsdf = Bsdf::make(n, rgb(0.3f), rgb(0.5f), 20.f);
  int dof;
  double chi2 = chiSquareSphere(
      [&](Pcg32& r, Vec3f& w) {
        float a = r.next(), b = r.next(), c = r.next();
        BsdfSample s;
        bool ok = bsdf.sample(wo, a, b, c, s);
        w = s.wi;
        return ok;
      },
      [&](Vec3f w) { return double(bsdf.pdf(wo, w)); }, 600000, 30, 30, &dof);
  EXPECT_LT(chi2, chiSquareLimit(dof));
}

TEST(Sampling, BsdfPdfIntegratesToAtMostOneAndAlbedoBounded) {
  // Monte Carlo over the sphere with uniform directions: integral of pdf (<= 1: samples under
  // the surface are lost) and directional albedo integral of f cos (<= 1, energy conservation).
  Pcg32 rng = makeRng(3, 3);
  for (float ns : {1.f, 20.f, 90.f}) {
    Bsdf bsdf = Bsdf::make(Vec3f{0, 0, 1}, rgb(0.2f), rgb(0.8f), ns);
    Vec3f wo = normalize(Vec3f{0.1f, 0.f, 1.f});
    const int n = 2000000;
    double pdfSum = 0, albedo = 0;
    for (int i = 0; i < n; ++i) {
      Vec3f w = sampleUniformSphere(rng.next(), rng.next());
      pdfSum += bsdf.pdf(wo, w) / kInv4Pi;
      albedo += average(bsdf.eval(wo, w)) * std::max(0.f, w.z) / kInv4Pi;
    }
    pdfSum /= n;
    albedo /= n;
    EXPECT_LT(pdfSum, 1.02) << ns;
    EXPECT_GT(pdfSum, 0.9) << ns;
    EXPECT_LT(albedo, 1.01) << ns;
  }
}

TEST(Sampling, LambertianBsdfIsRhoOverPi) {
  Bsdf bsdf = Bsdf::make(Vec3f{0, 0, 1}, rgb(0.6f), RGB{}, 1.f);
  RGB f = bsdf.eval(normalize(Vec3f{1, 2, 3}), normalize(Vec3f{-1, 0, 2}));
  EXPECT_FLOAT_EQ(f.r, 0.6f / kPi);
  EXPECT_TRUE(isBlack(bsdf.eval(Vec3f{0, 0, 1}, Vec3f{0, 0, -1})));  // below the surface
}

TEST(Sampling, CdfSamplingSkipsZeroEntries) {
  float cdf[5] = {0.f, 0.25f, 0.25f, 0.75f, 1.f};
  EXPECT_EQ(sampleCdf(cdf, 4, 0.f), 0);
  EXPECT_EQ(sampleCdf(cdf, 4, 0.2499f), 0);
  EXPECT_EQ(sampleCdf(cdf, 4, 0.25f), 2);
  EXPECT_EQ(sampleCdf(cdf, 4, 0.9999f), 3);
}

TEST(Rng, SameCountersSameStreamDifferentCountersDiffer) {
  Pcg32 a = makeRng(42, 1, 2, 3), b = makeRng(42, 1, 2, 3), c = makeRng(42, 1, 2, 4), d = makeRng(43, 1, 2, 3);
  bool diffC = false, diffD = false;
  for (int i = 0; i < 16; ++i) {
    uint32_t x = a.nextU32();
    EXPECT_EQ(x, b.nextU32());
    diffC |= x != c.nextU32();
    diffD |= x != d.nextU32();
  }
  EXPECT_TRUE(diffC);
  EXPECT_TRUE(diffD);
}

TEST(Rng, UniformFloatsInUnitInterval) {
  Pcg32 r = makeRng(1, 2);
  std::vector<int> bins(32, 0);
  const int n = 320000;
  for (int i = 0; i < n; ++i) {
    float u = r.next();
    ASSERT_GE(u, 0.f);
    ASSERT_LT(u, 1.f);
    bins[size_t(u * 32)]++;
  }
  double chi2 = 0, e = n / 32.0;
  for (int b : bins) chi2 += (b - e) * (b - e) / e;
  EXPECT_LT(chi2, chiSquareLimit(31));
}

// A rectangle and viewpoints around it, near (inside the solid angle's steep part) and far.
struct RectCase {
  Vec3f corner, ex, ey, o;
};
std::vector<RectCase> rectCases() {
  Vec3f c{-0.4f, 0.2f, 1.f}, ex{1.2f, 0.f, 0.3f}, ey = normalize(cross(Vec3f{1.2f, 0.f, 0.3f}, Vec3f{0, 0, 1})) * 0.7f;
  return {{c, ex, ey, Vec3f{0, 0, 0}},           {c, ex, ey, Vec3f{0.1f, 0.5f, 0.95f}},
          {c, ex, ey, Vec3f{3.f, -4.f, 9.f}},     {c, ex, ey, c + ex * 0.5f + ey * 0.5f + cross(ex, ey) * 0.01f},
          {c, ex, ey, Vec3f{-20.f, 30.f, -5.f}}};
}

// Solid angle by the midpoint rule over the rectangle: sum of |cos| dA / d^2.
double numericSolidAngle(const RectCase& r, int n) {
  Vec3f nrm = normalize(cross(r.ex, r.ey));
  double area = double(length(cross(r.ex, r.ey))) / (double(n) * n), sum = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      Vec3f q = r.corner + r.ex * ((i + 0.5f) / n) + r.ey * ((j + 0.5f) / n) - r.o;
      double d2 = double(lengthSquared(q));
      sum += std::fabs(double(dot(q, nrm))) / (d2 * std::sqrt(d2)) * area;
    }
  return sum;
}

TEST(Sampling, SphericalRectangleSolidAngleMatchesTheIntegral) {
  int single = 0, dbl = 0;
  for (const RectCase& r : rectCases()) {
    SphericalRect sr{};
    ASSERT_TRUE(makeSphericalRect(r.corner, r.ex, r.ey, r.o, sr));
    double expected = numericSolidAngle(r, 1200);
    EXPECT_NEAR(sr.solidAngle, expected, 2e-3 * expected + 1e-7) << "viewpoint " << r.o.x << " " << r.o.y << " " << r.o.z;
    (sr.single ? single : dbl) += 1;
    if (sr.single) {
      // The float setup agrees with the double one to 1e-4 of the solid angle.
      double b0, b1, k;
      double sa = detail::rectAngles<double>(sr.x0, sr.x1, sr.y0, sr.y1, sr.z0, b0, b1, k);
      EXPECT_NEAR(sr.solidAngle, sa, 1e-4 * sa);
      EXPECT_NEAR(sr.k, k, 1e-5);
    }
  }
  // The cases cover both precisions (kRectFloatSolidAngle).
  EXPECT_GT(single, 0);
  EXPECT_GT(dbl, 0);
}

// Samples land on the rectangle, uniformly in solid angle: each of 4 x 4 cells of the
// rectangle receives its share of the solid angle (chi-square against the numerical share).
TEST(Sampling, SphericalRectangleSamplesAreUniformInSolidAngle) {
  for (const RectCase& r : rectCases()) {
    SphericalRect sr{};
    ASSERT_TRUE(makeSphericalRect(r.corner, r.ex, r.ey, r.o, sr));
    const int cells = 4, n = 200000;
    std::vector<double> observed(cells * cells, 0.0), expected(cells * cells, 0.0);
    double total = numericSolidAngle(r, 800);
    for (int i = 0; i < cells; ++i)
      for (int j = 0; j < cells; ++j) {
        RectCase sub{r.corner + r.ex * (float(i) / cells) + r.ey * (float(j) / cells), r.ex * (1.f / cells),
                     r.ey * (1.f / cells), r.o};
        expected[size_t(i * cells + j)] = n * numericSolidAngle(sub, 200) / total;
      }
    Pcg32 rng = makeRng(11, 2);
    float e11 = lengthSquared(r.ex), e22 = lengthSquared(r.ey);
    Vec3f nrm = normalize(cross(r.ex, r.ey));
    for (int k = 0; k < n; ++k) {
      Vec3f q = sampleSphericalRect(sr, rng.next(), rng.next()) - r.corner;
      ASSERT_LT(std::fabs(dot(q, nrm)), 1e-4f * (1.f + length(r.o - r.corner)));
      float u = dot(q, r.ex) / e11, v = dot(q, r.ey) / e22;
      ASSERT_GE(u, -1e-4f);
      ASSERT_LE(u, 1.f + 1e-4f);
      ASSERT_GE(v, -1e-4f);
      ASSERT_LE(v, 1.f + 1e-4f);
      int i = std::min(cells - 1, std::max(0, int(u * cells))), j = std::min(cells - 1, std::max(0, int(v * cells)));
      observed[size_t(i * cells + j)] += 1;
    }
    double chi2 = 0;
    for (size_t c = 0; c < observed.size(); ++c)
      chi2 += (observed[c] - expected[c]) * (observed[c] - expected[c]) / expected[c];
    EXPECT_LT(chi2, chiSquareLimit(cells * cells - 1)) << "viewpoint " << r.o.x << " " << r.o.y << " " << r.o.z;
  }
}

}  // namespace
}  // namespace plc
