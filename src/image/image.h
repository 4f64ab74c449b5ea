#pragma once
// A linear-RGB float image, row-major, pixel (0,0) at the top-left.
#include <string>
#include <vector>

#include "core/rgb.h"

namespace plc {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<RGB> pixels;

  Image() = default;
  Image(int w, int h) : width(w), height(h), pixels(size_t(w) * size_t(h)) {}
  RGB& at(int x, int y) { return pixels[size_t(y) * size_t(width) + size_t(x)]; }
  const RGB& at(int x, int y) const { return pixels[size_t(y) * size_t(width) + size_t(x)]; }
};

}  // namespace plc
