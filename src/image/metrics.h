#pragma once
// Image statistics for regression and convergence checks: error of an image against a reference.
#include <string>

#include "core/rgb.h"
#include "image/image.h"

namespace plc {

struct ImageComparison {
  double rms = 0;     // sqrt(mean((a-b)^2)) over pixels and channels
  double relmse = 0;  // mean((a-b)^2 / (b^2 + 0.01)): relative, so dark regions still count
  double meanA = 0;   // mean of a over pixels and channels
  double meanB = 0;   // mean of b over pixels and channels
};

// Compares a against the reference b; throws plc::Error when the sizes differ.
ImageComparison compareImages(const Image& a, const Image& b);

// Per-channel |a - b|; throws plc::Error when the sizes differ.
Image absDifference(const Image& a, const Image& b);

// Mean over pixels and channels (0 for an empty image), accumulated in double.
double imageMean(const Image& img);
RGB imageMeanRGB(const Image& img);

// Block means: a and b averaged over size x size blocks (over channels too; partial blocks
// at the right and bottom edges are left out), and the block where a departs most from b,
// relative to b.
struct BlockComparison {
  int size = 0, blocks = 0;
  double worstRel = 0;   // (mean_a - mean_b) / mean_b in the worst block (signed)
  int worstX = 0, worstY = 0;  // its top-left pixel
  double within3 = 0;    // fraction of blocks within 3% of b
};
// Blocks whose reference mean is 0 are skipped. Throws plc::Error when the sizes differ.
BlockComparison compareBlocks(const Image& a, const Image& b, int size);

// One line, no newline: "rms=... relmse=... mean_a=... mean_b=...".
std::string formatComparison(const ImageComparison& c);

}  // namespace plc
