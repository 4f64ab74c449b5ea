#include "image/metrics.h"

#include <fmt/core.h>

#include <cmath>

#include "core/error.h"

namespace plc {
namespace {

// Checks both the declared size and the pixel vectors, so the loops below never overrun.
void checkSameSize(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.pixels.size() != b.pixels.size())
    throw Error(fmt::format("image sizes differ: {}x{} vs {}x{}", a.width, a.height, b.width, b.height));
}

}  // namespace

ImageComparison compareImages(const Image& a, const Image& b) {
  checkSameSize(a, b);
  ImageComparison c;
  const size_t n = a.pixels.size() * 3;
  if (n == 0) return c;  // nothing to compare: report zeros rather than NaN
  // Double accumulators: float sums over megapixel images lose the small errors we look for.
  double sumSq = 0, sumRel = 0, sumA = 0, sumB = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i)
    for (int ch = 0; ch < 3; ++ch) {
      const double va = a.pixels[i][ch], vb = b.pixels[i][ch];
      const double d2 = (va - vb) * (va - vb);
      sumSq += d2;
      sumRel += d2 / (vb * vb + 0.01);
      sumA += va;
      sumB += vb;
    }
  c.rms = std::sqrt(sumSq / double(n));
  c.relmse = sumRel / double(n);
  c.meanA = sumA / double(n);
  c.meanB = sumB / double(n);
  return c;
}

Image absDifference(const Image& a, const Image& b) {
  checkSameSize(a, b);
  Image d;
  d.width = a.width;
  d.height = a.height;
  d.pixels.resize(a.pixels.size());
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    const RGB& pa = a.pixels[i];
    const RGB& pb = b.pixels[i];
    d.pixels[i] = RGB{std::fabs(pa.r - pb.r), std::fabs(pa.g - pb.g), std::fabs(pa.b - pb.b)};
  }
  return d;
}

RGB imageMeanRGB(const Image& img) {
  if (img.pixels.empty()) return RGB{};
  double r = 0, g = 0, b = 0;
  for (const RGB& p : img.pixels) {
    r += p.r;
    g += p.g;
    b += p.b;
  }
  const double n = double(img.pixels.size());
  return RGB{float(r / n), float(g / n), float(b / n)};
}

double imageMean(const Image& img) {
  if (img.pixels.empty()) return 0.0;
  double sum = 0;
  for (const RGB& p : img.pixels) sum += double(p.r) + double(p.g) + double(p.b);
  return sum / (3.0 * double(img.pixels.size()));
}

BlockComparison compareBlocks(const Image& a, const Image& b, int size) {
  if (a.width != b.width || a.height != b.height) throw Error("images differ in size");
  BlockComparison c;
  c.size = size;
  int within = 0;
  for (int by = 0; by + size <= a.height; by += size)
    for (int bx = 0; bx + size <= a.width; bx += size) {
      double sa = 0, sb = 0;
      for (int y = by; y < by + size; ++y)
        for (int x = bx; x < bx + size; ++x) {
          sa += double(a.at(x, y).r) + a.at(x, y).g + a.at(x, y).b;
          sb += double(b.at(x, y).r) + b.at(x, y).g + b.at(x, y).b;
        }
      if (!(sb > 0)) continue;
      double rel = (sa - sb) / sb;
      ++c.blocks;
      within += std::fabs(rel) <= 0.03;
      if (std::fabs(rel) > std::fabs(c.worstRel) || c.blocks == 1) {
        c.worstRel = rel;
        c.worstX = bx;
        c.worstY = by;
      }
    }
  c.within3 = c.blocks > 0 ? double(within) / c.blocks : 0.0;
  return c;
}

std::string formatComparison(const ImageComparison& c) {
  return fmt::format("rms={:.6g} relmse={:.6g} mean_a={:.6g} mean_b={:.6g}", c.rms, c.relmse, c.meanA, c.meanB);
}

}  // namespace plc
