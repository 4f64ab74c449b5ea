// Image file I/O: bit-exact float round trips, on-disk layouts, sRGB PNG values, atomic writes,
// and clean plc::Error reports (never crashes) for missing or malformed input.
#include "image/image_io.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <gtest/gtest.h>
#include <half.h>
#include <stb_image.h>
#include <stb_image_write.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"

namespace plc {
namespace {

namespace fs = std::filesystem;

class ImageIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("plc_image_io_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  std::vector<std::string> dirEntries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename());
    return names;
  }

  fs::path dir_;
};

std::string readBytes(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void writeBytes(const std::string& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

Image randomImage(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> dist(-100.f, 100.f);
  Image img(w, h);
  for (RGB& p : img.pixels) p = RGB{dist(rng), dist(rng) * 1e-20f, dist(rng) * 1e20f};
  img.pixels[0] = RGB{0.f, -0.f, 1e-42f};  // signed zero and a denormal must survive too
  return img;
}

void expectBitExact(const Image& a, const Image& b) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  EXPECT_EQ(0, std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(RGB)));
}

// Expects fn to throw plc::Error whose message names p.
template <typename F>
void expectErrorNaming(const std::string& p, F fn) {
  try {
    fn();
    ADD_FAILURE() << "no exception for " << p;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

float floatLE(const std::string& s, size_t offset) {
  uint32_t u = 0;
  for (int i = 0; i < 4; ++i) u |= uint32_t((unsigned char)s[offset + i]) << (8 * i);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

TEST_F(ImageIoTest, ExrRoundTripIsBitExact) {
  for (auto [w, h] : {std::pair{7, 5}, {1, 1}, {3, 64}, {130, 2}}) {
    const Image img = randomImage(w, h, unsigned(w * 100 + h));
    writeImage(path("a.exr"), img);
    expectBitExact(readImage(path("a.exr")), img);
  }
}

TEST_F(ImageIoTest, PfmRoundTripIsBitExact) {
  for (auto [w, h] : {std::pair{7, 5}, {1, 1}, {3, 64}, {130, 2}}) {
    const Image img = randomImage(w, h, unsigned(w * 100 + h));
    writeImage(path("a.PFM"), img);  // extension matching ignores case
    expectBitExact(readImage(path("a.PFM")), img);
  }
}

// Radiance HDR (RGBE: 8-bit mantissas with a shared exponent), read through stb_image: within
// RGBE's precision, rows top to bottom; a file that is not HDR is a one-line error naming it.
TEST_F(ImageIoTest, RadianceHdrIsReadWithinRgbePrecision) {
  const int w = 5, h = 3;
  std::vector<float> data;
  for (int i = 0; i < w * h * 3; ++i) data.push_back(0.01f * float(i * i + 1));
  ASSERT_NE(stbi_write_hdr(path("a.hdr").c_str(), w, h, 3, data.data()), 0);
  Image img = readImage(path("a.hdr"));
  ASSERT_EQ(img.width, w);
  ASSERT_EQ(img.height, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        const float* px = &data[size_t((y * w + x) * 3)];
        // The shared exponent: each channel to 1/128 of the pixel's largest.
        EXPECT_NEAR(img.at(x, y)[c], px[c], maxf(px[0], maxf(px[1], px[2])) / 128.f) << x << "," << y;
      }
  std::ofstream(path("bad.hdr")) << "not an image";
  try {
    readImage(path("bad.hdr"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path("bad.hdr") + ": not a Radiance HDR image", 0), 0u) << e.what();
  }
}

TEST_F(ImageIoTest, PfmHeaderAndBottomToTopRows) {
  const Image img = randomImage(7, 5, 1);
  writeImage(path("a.pfm"), img);
  const std::string bytes = readBytes(path("a.pfm"));
  const std::string header = "PF\n7 5\n-1.0\n";
  ASSERT_EQ(bytes.size(), header.size() + 7 * 5 * 12);
  EXPECT_EQ(bytes.substr(0, header.size()), header);
  for (int x = 0; x < 7; ++x) {  // first stored row = image bottom row (y = 4)
    const size_t o = header.size() + size_t(x) * 12;
    EXPECT_EQ(floatLE(bytes, o + 0), img.at(x, 4).r);
    EXPECT_EQ(floatLE(bytes, o + 4), img.at(x, 4).g);
    EXPECT_EQ(floatLE(bytes, o + 8), img.at(x, 4).b);
  }
  // Last stored row = image top row.
  EXPECT_EQ(floatLE(bytes, bytes.size() - 12), img.at(6, 0).r);
}

TEST_F(ImageIoTest, PfmReadsBigEndianAndGrayscale) {
  // 2x1 grayscale, big-endian (positive scale): values 1.0 (0x3f800000) and -2.0 (0xc0000000).
  writeBytes(path("g.pfm"), std::string("Pf\n2 1\n1.0\n\x3f\x80\0\0\xc0\0\0\0", 19));
  const Image g = readImage(path("g.pfm"));
  ASSERT_EQ(g.width, 2);
  ASSERT_EQ(g.height, 1);
  EXPECT_EQ(g.at(0, 0).r, 1.f);
  EXPECT_EQ(g.at(0, 0).b, 1.f);
  EXPECT_EQ(g.at(1, 0).g, -2.f);
  // 1x2 color, big-endian: bottom row stored first.
  std::string data = "PF\n1 2\n1\n";
  data += std::string("\x3f\x80\0\0\x3f\x80\0\0\x3f\x80\0\0", 12);  // bottom: 1,1,1
  data += std::string("\0\0\0\0\0\0\0\0\x40\0\0\0", 12);            // top: 0,0,2
  writeBytes(path("c.pfm"), data);
  const Image c = readImage(path("c.pfm"));
  ASSERT_EQ(c.height, 2);
  EXPECT_EQ(c.at(0, 1).r, 1.f);
  EXPECT_EQ(c.at(0, 0).r, 0.f);
  EXPECT_EQ(c.at(0, 0).b, 2.f);
}

TEST_F(ImageIoTest, ExrReadsHalfChannelsWithDataWindowOffset) {
  // A half-float file whose data window starts at (3, 2): the image is the data window.
  const Imath::Box2i dw(Imath::V2i(3, 2), Imath::V2i(6, 4));  // 4x3
  Imf::Header header(Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(9, 9)), dw);
  std::vector<half> r(12), g(12), b(12);
  for (int i = 0; i < 12; ++i) {
    r[i] = half(float(i));
    g[i] = half(0.5f * float(i));
    b[i] = half(-float(i));
  }
  Imf::FrameBuffer fb;
  for (auto [name, vec] : {std::pair{"R", &r}, {"G", &g}, {"B", &b}}) {
    header.channels().insert(name, Imf::Channel(Imf::HALF));
    fb.insert(name, Imf::Slice::Make(Imf::HALF, vec->data(), dw, sizeof(half), 4 * sizeof(half)));
  }
  {
    Imf::OutputFile file(path("h.exr").c_str(), header);
    file.setFrameBuffer(fb);
    file.writePixels(3);
  }
  const Image img = readImage(path("h.exr"));
  ASSERT_EQ(img.width, 4);
  ASSERT_EQ(img.height, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) {
      const int i = y * 4 + x;
      EXPECT_EQ(img.at(x, y).r, float(i));
      EXPECT_EQ(img.at(x, y).g, 0.5f * float(i));
      EXPECT_EQ(img.at(x, y).b, -float(i));
    }
}

TEST_F(ImageIoTest, ExrWithoutRgbChannelsIsAnError) {
  Imf::Header header(2, 2);
  header.channels().insert("Y", Imf::Channel(Imf::FLOAT));
  std::vector<float> y(4, 1.f);
  Imf::FrameBuffer fb;
  fb.insert("Y", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(y.data()), 4, 8));
  {
    Imf::OutputFile file(path("y.exr").c_str(), header);
    file.setFrameBuffer(fb);
    file.writePixels(2);
  }
  expectErrorNaming(path("y.exr"), [&] { readImage(path("y.exr")); });
}

TEST_F(ImageIoTest, PngIsSrgbEncodedWithExposure) {
  Image img(4, 2);
  img.at(0, 0) = RGB{0.f, 0.5f, 1.f};
  img.at(1, 0) = RGB{-1.f, 7.f, 0.25f};  // out-of-range values clamp
  img.at(3, 1) = RGB{0.25f, 0.25f, 0.25f};
  writeImage(path("a.png"), img);
  writeImage(path("b.png"), img, 1.f);  // +1 stop doubles: 0.25 -> 0.5
  int w = 0, h = 0, n = 0;
  unsigned char* a = stbi_load(path("a.png").c_str(), &w, &h, &n, 3);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(w, 4);
  EXPECT_EQ(h, 2);
  EXPECT_EQ(a[0], 0);
  EXPECT_EQ(a[1], 188);
  EXPECT_EQ(a[2], 255);
  EXPECT_EQ(a[3], 0);
  EXPECT_EQ(a[4], 255);
  EXPECT_EQ(a[5], 137);  // srgbEncode(0.25) * 255 = 136.98
  EXPECT_EQ(a[(1 * 4 + 3) * 3], 137);
  stbi_image_free(a);
  unsigned char* b = stbi_load(path("b.png").c_str(), &w, &h, &n, 3);
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b[1], 255);  // 0.5 * 2 = 1
  EXPECT_EQ(b[5], 188);  // 0.25 * 2 = 0.5
  EXPECT_EQ(b[(1 * 4 + 3) * 3 + 2], 188);
  stbi_image_free(b);
}

TEST(ImageIoSrgb, EncodeDecodeAreInverse) {
  EXPECT_FLOAT_EQ(srgbEncode(0.f), 0.f);
  EXPECT_FLOAT_EQ(srgbEncode(1.f), 1.f);
  EXPECT_NEAR(srgbEncode(0.5f), 0.735357f, 1e-5f);
  EXPECT_NEAR(srgbEncode(0.002f), 0.02584f, 1e-6f);  // linear segment
  for (int i = 0; i <= 1000; ++i) {
    const float x = float(i) / 1000.f;
    EXPECT_NEAR(srgbDecode(srgbEncode(x)), x, 1e-6f) << x;
  }
}

TEST(ImageIoExtension, LowerExtension) {
  EXPECT_EQ(lowerExtension("out/a.EXR"), ".exr");
  EXPECT_EQ(lowerExtension("a.b/c.Pfm"), ".pfm");
  EXPECT_EQ(lowerExtension("a.b/noext"), "");
  EXPECT_EQ(lowerExtension("plain"), "");
}

TEST_F(ImageIoTest, UnknownExtensionIsAnError) {
  try {
    writeImage(path("a.xyz"), Image(2, 2));
    ADD_FAILURE() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), path("a.xyz") + ": unknown image extension '.xyz' (use .exr, .pfm or .png)");
  }
  EXPECT_TRUE(dirEntries().empty());
}

TEST_F(ImageIoTest, WriteToMissingDirectoryNamesPath) {
  for (const char* name : {"nodir/x.exr", "nodir/x.pfm", "nodir/x.png"}) {
    const std::string p = path(name);
    try {
      writeImage(p, Image(3, 2));
      ADD_FAILURE() << "no exception for " << p;
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()), p + ": cannot write: No such file or directory");
    }
  }
}

TEST_F(ImageIoTest, FailedWriteKeepsExistingFile) {
  const std::string original = "original bytes, not an image";
  Image bad(3, 2);
  bad.pixels.pop_back();  // pixel count no longer matches width*height
  for (const char* name : {"keep.exr", "keep.pfm", "keep.png"}) {
    const std::string p = path(name);
    writeBytes(p, original);
    expectErrorNaming(p, [&] { writeImage(p, Image(0, 5)); });
    expectErrorNaming(p, [&] { writeImage(p, bad); });
    EXPECT_EQ(readBytes(p), original);
  }
  EXPECT_EQ(dirEntries().size(), 3u);  // no temporary files left behind
}

TEST_F(ImageIoTest, SuccessfulWriteReplacesExistingFile) {
  writeBytes(path("a.pfm"), "old");
  const Image img = randomImage(2, 3, 9);
  writeImage(path("a.pfm"), img);
  expectBitExact(readImage(path("a.pfm")), img);
  EXPECT_EQ(dirEntries(), std::vector<std::string>{"a.pfm"});
}

TEST_F(ImageIoTest, ReadingMissingFileNamesPath) {
  for (const char* name : {"missing.exr", "missing.pfm"}) {
    try {
      readImage(path(name));
      ADD_FAILURE() << "no exception";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()), path(name) + ": cannot open: No such file or directory");
    }
  }
  expectErrorNaming(path("a.png"), [&] { readImage(path("a.png")); });  // unsupported for read
}

TEST_F(ImageIoTest, MalformedPfmIsAnError) {
  const std::string pixel(12, '\0');
  const std::vector<std::string> cases = {
      "",
      "P",
      "PF",
      "P6\n1 1\n255\n",
      "PF\n1 1\n-1.0\n" + pixel.substr(0, 11),  // truncated data
      "PF\n2 2\n-1.0\n" + pixel,                // truncated data
      "Pf\n2 1\n-1.0\n" + pixel.substr(0, 7),   // truncated grayscale
      "PF\n100000 100000\n-1.0\n" + pixel,      // absurd size
      "PF\n99999999999999999999999 1\n-1.0\n",  // overflowing size
      "PF\n0 5\n-1.0\n",
      "PF\n-3 5\n-1.0\n",
      "PF\n3x 5\n-1.0\n",
      "PF\nabc def\n-1.0\n",
      "PF\n1 1\n0.0\n" + pixel,  // zero scale says nothing about byte order
      "PF\n1 1\nnan\n" + pixel,
      "PF\n1 1\n-1.0",  // header never ends
      "PF\n1 1\n-1.0x" + pixel,
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string p = path("bad" + std::to_string(i) + ".pfm");
    writeBytes(p, cases[i]);
    expectErrorNaming(p, [&] { readImage(p); });
  }
}

TEST_F(ImageIoTest, GarbageExrIsAnError) {
  std::mt19937 rng(5);
  std::string garbage(4096, '\0');
  for (char& c : garbage) c = char(rng());
  writeBytes(path("g.exr"), garbage);
  expectErrorNaming(path("g.exr"), [&] { readImage(path("g.exr")); });
  writeBytes(path("e.exr"), "");
  expectErrorNaming(path("e.exr"), [&] { readImage(path("e.exr")); });
  // The EXR magic number followed by garbage.
  writeBytes(path("m.exr"), std::string("\x76\x2f\x31\x01", 4) + garbage);
  expectErrorNaming(path("m.exr"), [&] { readImage(path("m.exr")); });
}

TEST_F(ImageIoTest, TruncatedFilesAreErrors) {
  // Every proper prefix of a valid file must be rejected (or, for EXR, at least not crash).
  writeImage(path("full.exr"), randomImage(9, 17, 3));
  writeImage(path("full.pfm"), randomImage(9, 17, 3));
  for (const char* ext : {".exr", ".pfm"}) {
    const std::string full = readBytes(path(std::string("full") + ext));
    const std::string p = path(std::string("cut") + ext);
    for (size_t n = 0; n < full.size(); n += 7) {
      writeBytes(p, full.substr(0, n));
      expectErrorNaming(p, [&] { readImage(p); });
    }
  }
}

TEST_F(ImageIoTest, CorruptedFilesNeverCrash) {
  // Random byte damage: reading may succeed or throw plc::Error, but nothing else.
  std::mt19937 rng(11);
  writeImage(path("full.exr"), randomImage(16, 16, 4));
  writeImage(path("full.pfm"), randomImage(16, 16, 4));
  for (const char* ext : {".exr", ".pfm"}) {
    const std::string full = readBytes(path(std::string("full") + ext));
    const std::string p = path(std::string("bad") + ext);
    for (int trial = 0; trial < 200; ++trial) {
      std::string damaged = full;
      const int flips = 1 + int(rng() % 8);
      for (int k = 0; k < flips; ++k) damaged[rng() % damaged.size()] = char(rng());
      writeBytes(p, damaged);
      try {
        readImage(p);
      } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
      }
    }
  }
}

}  // namespace
}  // namespace plc
