#pragma once
// Accumulates whole passes (path tracing) or iterations (progressive lightcuts); the image
// is their average. Sums are double so that thousands of passes lose no precision.
#include <vector>

#include "image/image.h"

namespace plc {

class Film {
 public:
  Film(int width, int height) : m_width(width), m_height(height), m_sum(size_t(width) * size_t(height) * 3, 0.0) {}

  int width() const { return m_width; }
  int height() const { return m_height; }
  int passes() const { return m_passes; }

  void addPass(const Image& pass) {
    for (size_t i = 0; i < pass.pixels.size(); ++i)
      for (int c = 0; c < 3; ++c) m_sum[3 * i + c] += double(pass.pixels[i][c]);
    ++m_passes;
  }

  // Adds the sums of `passes` passes (a block rendered elsewhere, summed in double).
  void addSums(const std::vector<double>& sums, int passes) {
    for (size_t i = 0; i < m_sum.size() && i < sums.size(); ++i) m_sum[i] += sums[i];
    m_passes += passes;
  }

  // The raw state, for checkpoints: per-pixel channel sums and the pass count.
  const std::vector<double>& sums() const { return m_sum; }
  void restore(std::vector<double> sums, int passes) {
    m_sum = std::move(sums);
    m_passes = passes;
  }

  Image average() const {
    Image img(m_width, m_height);
    double inv = m_passes > 0 ? 1.0 / m_passes : 0.0;
    for (size_t i = 0; i < img.pixels.size(); ++i)
      for (int c = 0; c < 3; ++c) img.pixels[i][c] = float(m_sum[3 * i + c] * inv);
    return img;
  }

 private:
  int m_width, m_height;
  std::vector<double> m_sum;
  int m_passes = 0;
};

}  // namespace plc
