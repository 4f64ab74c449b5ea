// Progressive lightcuts keeps memory bounded: each iteration's VPLs and trees are freed
// whole, so peak RSS after 64 iterations is within 8% of that after 4.
#include <gtest/gtest.h>

#include <regex>

#include "test_util.h"

namespace plc {
namespace {

size_t peakRss(int iterations) {
  test::TempDir dir;
  // 200k VPLs per iteration (about 18 MB of VPLs and trees) on a tiny image: VPL memory
  // dominates what the process holds.
  auto r = test::runPlc("render " + test::sourcePath("scenes/cornell-box/cornell-box.json") +
                        " --integrator lightcuts --vpls 200000 --max-cut 16 --spp 1 --direct vpl --no-compensate --width 32 "
                        "--height 32 --iterations " +
                        std::to_string(iterations) + " --stats -q -o " + dir.file("x.exr"));
  EXPECT_EQ(r.exitCode, 0) << r.err;
  std::smatch m;
  EXPECT_TRUE(std::regex_search(r.out, m, std::regex("\"peak_rss_bytes\": ([0-9]+)"))) << r.out;
  return m.size() > 1 ? size_t(std::stoull(m[1])) : 0;
}

TEST(Memory, PeakRssDoesNotGrowWithIterations) {
#if defined(PLC_SANITIZE)
  GTEST_SKIP() << "AddressSanitizer keeps freed memory in quarantine: RSS says nothing about the renderer";
#endif
  size_t four = peakRss(4), many = peakRss(32);
  RecordProperty("peak_rss_4", std::to_string(four));
  RecordProperty("peak_rss_32", std::to_string(many));
  ASSERT_GT(four, 0u);
  // 8%: the peak over 32 iterations is that of the largest of 32 VPL sets, whose size varies
  // by a few percent around the target (a leak of one iteration's VPLs would add about 60%).
  EXPECT_LT(double(many), 1.08 * double(four)) << "4 iterations: " << four << " bytes, 32: " << many;
}

TEST(Memory, BudgetChoosesTheVplCountAndRejectsWhatCannotFit) {
  test::TempDir dir;
  // cornell-point: its render block sets no VPL count (the others' does, which a budget
  // then only checks).
  std::string base = "render " + test::sourcePath("scenes/cornell-point/cornell-point.json") +
                     " --integrator lightcuts --width 32 --height 32 --spp 1 --max-cut 16 --iterations 1 -q --stats -o " +
                     dir.file("x.exr");
  auto fit = test::runPlc(base + " --memory-budget 4M");
  ASSERT_EQ(fit.exitCode, 0) << fit.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(fit.out, m, std::regex("\"vpls\": ([0-9]+)")));
  size_t vpls = std::stoull(m[1]);
  EXPECT_GT(vpls, 30000u);  // 4 MiB at about 100 bytes a VPL
  EXPECT_LT(vpls, 46000u);
  auto over = test::runPlc(base + " --memory-budget 4M --vpls 100000");
  EXPECT_EQ(over.exitCode, 2);
  EXPECT_NE(over.err.find("does not fit --memory-budget 4M"), std::string::npos) << over.err;
  auto bad = test::runPlc(base + " --memory-budget lots");
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find("--memory-budget"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace plc
