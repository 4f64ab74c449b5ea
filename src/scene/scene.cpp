#include "scene/scene.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace plc {

namespace {

// Bilinear between the four texels around (x, y), in texels with their centres at integers;
// texel(xi, yi) gives each (wrapped as the texture says).
template <typename Texel>
RGB bilinear(float x, float y, const Texel& texel) {
  int x0 = int(floorf(x)), y0 = int(floorf(y));
  float fx = x - float(x0), fy = y - float(y0);
  return (texel(x0, y0) * (1 - fx) + texel(x0 + 1, y0) * fx) * (1 - fy) +
         (texel(x0, y0 + 1) * (1 - fx) + texel(x0 + 1, y0 + 1) * fx) * fy;
}

}  // namespace

RGB Texture::lookup(float u, float v) const {
  if (width <= 0 || height <= 0) return rgb(1.f);
  u *= uScale;
  v *= vScale;
  float tu = uv[0] * u + uv[1] * v + uv[2], tv = uv[3] * u + uv[4] * v + uv[5];
  u = tu;
  v = tv;
  // Texel centers at half-integers; OBJ's v runs bottom to top, image rows top to bottom.
  if (wrapU != Wrap::Repeat || wrapV != Wrap::Repeat) {
    // A texel index of either axis, wrapped; false where zero or one wrap leaves the image.
    auto wrap = [](int i, int n, Wrap w, int& out) {
      if (i >= 0 && i < n) {
        out = i;
        return true;
      }
      switch (w) {
        case Wrap::Repeat: out = ((i % n) + n) % n; return true;
        case Wrap::Mirror: {
          int m = ((i % (2 * n)) + 2 * n) % (2 * n);
          out = m < n ? m : 2 * n - 1 - m;
          return true;
        }
        case Wrap::Clamp: out = i < 0 ? 0 : n - 1; return true;
        default: return false;
      }
    };
    auto texel = [&](int xi, int yi) {
      int x, y;
      bool inU = wrap(xi, width, wrapU, x), inV = wrap(yi, height, wrapV, y);
      if (!inU || !inV) return rgb((!inU ? wrapU : wrapV) == Wrap::One ? 1.f : 0.f);
      return texels[size_t(y) * size_t(width) + size_t(x)];
    };
    if (!std::isfinite(u) || !std::isfinite(v)) return rgb(0.f);
    // Into one period (repeat: 1, mirror: 2), or near the image (clamp, zero and one hold
    // beyond it), so that indices stay small.
    auto reduce = [](float t, Wrap w) {
      if (w == Wrap::Repeat) return t - floorf(t);
      if (w == Wrap::Mirror) return t - 2.f * floorf(0.5f * t);
      return std::max(-1.f, std::min(2.f, t));
    };
    u = reduce(u, wrapU);
    v = reduce(v, wrapV);
    float x = u * float(width), y = (1.f - v) * float(height);
    if (nearest) {  // u = 1 (v = 0) is the last column (row), as without wraps
      int xi = int(floorf(x)), yi = int(floorf(y));
      if (u >= 0.f && u <= 1.f) xi = std::min(xi, width - 1);
      if (v >= 0.f && v <= 1.f) yi = std::min(yi, height - 1);
      return texel(xi, yi);
    }
    return bilinear(x - 0.5f, y - 0.5f, texel);
  }
  if (nearest) {
    int xi = std::min(width - 1, int((u - floorf(u)) * float(width)));
    int yi = std::min(height - 1, int((1.f - (v - floorf(v))) * float(height)));
    return texels[size_t(std::max(0, yi)) * size_t(width) + size_t(std::max(0, xi))];
  }
  float x = (u - floorf(u)) * float(width) - 0.5f;
  float y = (1.f - (v - floorf(v))) * float(height) - 0.5f;
  return bilinear(x, y, [&](int xi, int yi) {
    xi = ((xi % width) + width) % width;
    yi = ((yi % height) + height) % height;
    return texels[size_t(yi) * size_t(width) + size_t(xi)];
  });
}

RGB Texture::mean() const {
  if (texels.empty()) return rgb(1.f);
  double r = 0.0, g = 0.0, b = 0.0;
  for (const RGB& c : texels) {
    r += c.r;
    g += c.g;
    b += c.b;
  }
  const double n = double(texels.size());
  return RGB{float(r / n), float(g / n), float(b / n)};
}

float Scene::triangleArea(size_t tri) const {
  return 0.5f * length(cross(vertex(tri, 1) - vertex(tri, 0), vertex(tri, 2) - vertex(tri, 0)));
}

Vec3f Scene::geometricNormal(size_t tri) const {
  return normalize(cross(vertex(tri, 1) - vertex(tri, 0), vertex(tri, 2) - vertex(tri, 0)));
}

bool Scene::hasMasks() const {
  for (const Material& m : materials)
    if (m.masked()) return true;
  return false;
}

float Scene::environmentPmf() const {
  for (size_t i = 0; i < lights.size(); ++i)
    if (lights[i].kind == LightRef::Environment) return lightPmf[i];
  return 0.f;
}

bool Scene::environmentLit() const {
  return hasEnvironment && !isBlack(environment.radiance) && (!environment.hasMap() || environment.distribution.integral > 0.f);
}

float Scene::portalArea() const {
  float a = 0.f;
  for (const Portal& p : portals) a += p.area;
  return a;
}

float Scene::portalCrossSection(Vec3f d) const {
  float a = 0.f;
  for (const Portal& p : portals) a += p.crossSection(d);
  return a;
}

void Scene::finalize() {
  if (!cornerColors.empty()) cornerColors.resize(3 * triangleCount(), rgb(1.f));
  bsdfParams.clear();
  for (Material& m : materials) {
    m.finalize();
    bsdfParams.push_back(m);
  }
  bounds = Bounds3f{};
  for (const Vec3f& p : positions) bounds.expand(p);
  for (const PointLight& l : pointLights) bounds.expand(l.position);
  if (bounds.empty()) bounds.expand(Vec3f{0, 0, 0});

  emitters.clear();
  lights.clear();
  triLightIndex.assign(triangleCount(), -1);
  std::vector<double> power;
  // Power estimates as in pbrt's PowerLightSampler: exact for area and point lights,
  // a scene-disk estimate for infinite lights.
  for (size_t t = 0; t < triangleCount(); ++t) {
    const Material& m = material(t);
    if (isBlack(m.ke)) continue;
    float area = triangleArea(t);
    if (!(area > 0.f)) continue;
    emitters.push_back(int(t));
    triLightIndex[t] = int(lights.size());
    lights.push_back({LightRef::Area, int(t)});
    // A textured emitter's by its mean over a few points (any estimate is unbiased: the
    // 1% uniform share below keeps every light's probability above zero).
    double le = luminance(m.ke);
    if (m.keTexture >= 0) {
      static const float pts[4][2] = {{1.f / 3, 1.f / 3}, {1.f / 6, 1.f / 6}, {2.f / 3, 1.f / 6}, {1.f / 6, 2.f / 3}};
      le = 0.0;
      for (const auto& p : pts) le += 0.25 * luminance(emission(t, p[0], p[1]));
    }
    power.push_back(le * area * kPi);
  }
  for (size_t i = 0; i < pointLights.size(); ++i) {
    lights.push_back({LightRef::Point, int(i)});
    // A spot's power: I times the solid angle of its falloff (full to the beam, then about
    // half of the transition ring).
    const PointLight& pl = pointLights[i];
    double solid = pl.isSpot() ? 2.0 * kPi * (1.0 - std::cos(0.5 * (double(pl.cutoff) + double(pl.beam)))) : 4.0 * kPi;
    power.push_back(solid * luminance(pl.intensity));
  }
  float r = std::max(sceneRadius(), 1e-3f);
  // With portals, what enters through them: E times the portals' cross-section for a
  // directional light, pi L times their area for the sky.
  for (size_t i = 0; i < directionalLights.size(); ++i) {
    lights.push_back({LightRef::Directional, int(i)});
    double section = portals.empty() ? double(kPi) * r * r : double(portalCrossSection(directionalLights[i].direction));
    power.push_back(section * luminance(directionalLights[i].irradiance));
  }
  if (hasEnvironment) environment.finalize();
  if (environmentLit()) {
    lights.push_back({LightRef::Environment, 0});
    if (!environment.hasMap()) {
      double flux = portals.empty() ? 4.0 * kPi * kPi * r * r : double(kPi) * portalArea();
      power.push_back(flux * luminance(environment.radiance));
    } else if (portals.empty()) {
      power.push_back(double(kPi) * r * r * environment.luminanceIntegral());
    } else {
      double flux = 0.0;
      for (const Portal& p : portals) flux += double(p.area) * environment.luminanceThrough(p.n);
      power.push_back(flux);
    }
  }
  double total = 0;
  for (double& p : power) {
    p = std::max(p, 0.0);
    total += p;
  }
  lightCdf.assign(lights.size() + 1, 0.f);
  lightPmf.assign(lights.size(), 0.f);
  if (total <= 0) {
    // Lights with zero luminance but non-zero color: fall back to uniform selection.
    for (double& p : power) p = 1.0;
    total = double(power.size());
  }
  // 1% of the probability is spread uniformly, so that no light, however dim next to the
  // others, rounds to a zero probability in the float CDF (it would never start a VPL path).
  for (double& p : power) p = 0.99 * p / total + 0.01 / double(power.size());
  total = 1.0;
  double acc = 0;
  for (size_t i = 0; i < lights.size(); ++i) {
    acc += power[i];
    lightCdf[i + 1] = float(acc / total);
  }
  if (!lights.empty()) lightCdf.back() = 1.f;
  // The pmf is read off the float CDF so that sampling and evaluation agree exactly.
  for (size_t i = 0; i < lights.size(); ++i) lightPmf[i] = lightCdf[i + 1] - lightCdf[i];
}

}  // namespace plc
