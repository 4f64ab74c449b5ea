// Image metrics against hand-computed values.
#include "image/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"

namespace plc {
namespace {

Image image2x1(RGB p0, RGB p1) {
  Image img(2, 1);
  img.at(0, 0) = p0;
  img.at(1, 0) = p1;
  return img;
}

TEST(Metrics, CompareHandComputed) {
  const Image a = image2x1(RGB{1.f, 0.f, 0.5f}, RGB{0.f, 2.f, 0.f});
  const Image b = image2x1(RGB{0.f, 0.f, 0.5f}, RGB{0.f, 1.f, 1.f});
  // Differences: 1, 0, 0, 0, 1, -1 -> squared sum 3 over 6 values.
  // relmse terms: 1/(0+0.01) = 100, 0, 0, 0, 1/(1+0.01), 1/(1+0.01).
  const ImageComparison c = compareImages(a, b);
  EXPECT_NEAR(c.rms, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(c.relmse, (100.0 + 2.0 / 1.01) / 6.0, 1e-12);
  EXPECT_NEAR(c.meanA, 3.5 / 6.0, 1e-12);
  EXPECT_NEAR(c.meanB, 2.5 / 6.0, 1e-12);
}

TEST(Metrics, ReferenceIsSecondArgument) {
  const Image a = image2x1(rgb(0.f), rgb(0.f));
  const Image b = image2x1(rgb(1.f), rgb(1.f));
  EXPECT_NEAR(compareImages(a, b).relmse, 1.0 / 1.01, 1e-12);
  EXPECT_NEAR(compareImages(b, a).relmse, 1.0 / 0.01, 1e-9);
}

TEST(Metrics, IdenticalImagesHaveZeroError) {
  const Image a = image2x1(RGB{0.25f, 3.f, -1.f}, RGB{7.f, 0.f, 0.125f});
  const ImageComparison c = compareImages(a, a);
  EXPECT_EQ(c.rms, 0.0);
  EXPECT_EQ(c.relmse, 0.0);
  EXPECT_NEAR(c.meanA, c.meanB, 0.0);
  EXPECT_NEAR(c.meanA, (0.25 + 3.0 - 1.0 + 7.0 + 0.125) / 6.0, 1e-12);
}

TEST(Metrics, SizeMismatchThrows) {
  try {
    compareImages(Image(2, 1), Image(1, 2));
    ADD_FAILURE() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "image sizes differ: 2x1 vs 1x2");
  }
  EXPECT_THROW(absDifference(Image(3, 3), Image(3, 2)), Error);
}

TEST(Metrics, AbsDifference) {
  const Image d = absDifference(image2x1(RGB{1.f, 0.f, 0.5f}, RGB{0.f, 2.f, 0.f}),
                                image2x1(RGB{0.f, 0.f, 0.75f}, RGB{0.f, 1.f, 1.f}));
  ASSERT_EQ(d.width, 2);
  ASSERT_EQ(d.height, 1);
  EXPECT_EQ(d.at(0, 0).r, 1.f);
  EXPECT_EQ(d.at(0, 0).g, 0.f);
  EXPECT_EQ(d.at(0, 0).b, 0.25f);
  EXPECT_EQ(d.at(1, 0).g, 1.f);
  EXPECT_EQ(d.at(1, 0).b, 1.f);
}

TEST(Metrics, Means) {
  const Image a = image2x1(RGB{1.f, 2.f, 3.f}, RGB{3.f, 4.f, 5.f});
  EXPECT_NEAR(imageMean(a), 3.0, 1e-12);
  const RGB m = imageMeanRGB(a);
  EXPECT_FLOAT_EQ(m.r, 2.f);
  EXPECT_FLOAT_EQ(m.g, 3.f);
  EXPECT_FLOAT_EQ(m.b, 4.f);
  EXPECT_EQ(imageMean(Image()), 0.0);
}

TEST(Metrics, FormatIsOneLine) {
  const Image a = image2x1(RGB{1.f, 0.f, 0.5f}, RGB{0.f, 2.f, 0.f});
  const Image b = image2x1(RGB{0.f, 0.f, 0.5f}, RGB{0.f, 1.f, 1.f});
  const std::string s = formatComparison(compareImages(a, b));
  // Checks s against ^rms=\S+ relmse=\S+ mean_a=\S+ mean_b=\S+$ by hand: std::regex trips a
  // false -Wmaybe-uninitialized in GCC 12's libstdc++ under the sanitizer build.
  std::vector<std::string> fields;
  for (size_t start = 0;;) {
    const size_t space = s.find(' ', start);
    fields.push_back(s.substr(start, space - start));
    if (space == std::string::npos) break;
    start = space + 1;
  }
  const std::vector<std::string> keys = {"rms=", "relmse=", "mean_a=", "mean_b="};
  ASSERT_EQ(fields.size(), keys.size()) << s;
  for (size_t i = 0; i < keys.size(); ++i) {
    EXPECT_EQ(fields[i].rfind(keys[i], 0), 0u) << s;
    EXPECT_GT(fields[i].size(), keys[i].size()) << s;
    EXPECT_EQ(fields[i].find_first_of("\t\n\r\f\v"), std::string::npos) << s;
  }
  EXPECT_EQ(formatComparison(ImageComparison{0.5, 1e-7, 0.25, 2.0}), "rms=0.5 relmse=1e-07 mean_a=0.25 mean_b=2");
}

TEST(Metrics, BlockMeansFindTheWorstBlock) {
  // 5x4 pixels in 2x2 blocks: 2x2 whole blocks, the last column left out.
  Image ref(5, 4), a(5, 4);
  for (RGB& p : ref.pixels) p = rgb(1.f);
  for (RGB& p : a.pixels) p = rgb(1.f);
  a.at(2, 2) = rgb(1.4f);   // block (2,2): mean 1.1, +10%
  a.at(0, 0) = rgb(0.98f);  // block (0,0): -0.5%
  a.at(4, 0) = rgb(9.f);    // outside every whole block
  BlockComparison c = compareBlocks(a, ref, 2);
  EXPECT_EQ(c.blocks, 4);
  EXPECT_NEAR(c.worstRel, 0.1, 1e-6);
  EXPECT_EQ(c.worstX, 2);
  EXPECT_EQ(c.worstY, 2);
  EXPECT_DOUBLE_EQ(c.within3, 0.75);
  EXPECT_THROW(compareBlocks(a, Image(4, 4), 2), Error);
}

}  // namespace
}  // namespace plc
