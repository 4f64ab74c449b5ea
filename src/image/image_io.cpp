#include "image/image_io.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStdIO.h>
#include <stb_image.h>
#include <stb_image_write.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string_view>

#include "core/error.h"
#include "core/file_io.h"

namespace plc {
namespace {

// Slices below address the three floats of an RGB directly, with a stride of one pixel.
static_assert(sizeof(RGB) == 3 * sizeof(float), "RGB must be three packed floats");

// Bounds a header may claim before we allocate for it: garbage must not exhaust memory.
constexpr int64_t kMaxDimension = 65536;
constexpr int64_t kMaxPixels = int64_t(1) << 28;


void checkImage(const std::string& path, const Image& img) {
  if (img.width <= 0 || img.height <= 0 || img.width > kMaxDimension || img.height > kMaxDimension ||
      img.pixels.size() != size_t(img.width) * size_t(img.height))
    throw fileError(path, "invalid image: " + std::to_string(img.width) + "x" + std::to_string(img.height) + " with " +
                              std::to_string(img.pixels.size()) + " pixels");
}

// ---- encoders: each turns an image into the file's bytes, touching no file ----

std::string encodeExr(const std::string& path, const Image& img) {
  try {
    Imf::Header header(img.width, img.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    for (const char* name : {"R", "G", "B"}) header.channels().insert(name, Imf::Channel(Imf::FLOAT));
    // OpenEXR's Slice wants a mutable pointer, but OutputFile only reads through it.
    char* base = reinterpret_cast<char*>(const_cast<RGB*>(img.pixels.data()));
    const size_t xStride = sizeof(RGB), yStride = sizeof(RGB) * size_t(img.width);
    Imf::FrameBuffer fb;
    fb.insert("R", Imf::Slice(Imf::FLOAT, base + 0 * sizeof(float), xStride, yStride));
    fb.insert("G", Imf::Slice(Imf::FLOAT, base + 1 * sizeof(float), xStride, yStride));
    fb.insert("B", Imf::Slice(Imf::FLOAT, base + 2 * sizeof(float), xStride, yStride));
    Imf::StdOSStream stream;
    {
      // The destructor writes the line-offset table, so it must run before str().
      Imf::OutputFile file(stream, header);
      file.setFrameBuffer(fb);
      file.writePixels(img.height);
    }
    return stream.str();
  } catch (const std::exception& e) {
    throw fileError(path, "cannot encode EXR: " + oneLine(e.what()));
  }
}

void appendFloatLE(std::string& out, float v) {
  uint32_t u;
  std::memcpy(&u, &v, 4);
  for (int i = 0; i < 4; ++i) out.push_back(char((u >> (8 * i)) & 0xffu));
}

std::string encodePfm(const Image& img) {
  std::string out = "PF\n" + std::to_string(img.width) + " " + std::to_string(img.height) +
                    "\n-1.0\n";  // negative scale = little-endian data
  out.reserve(out.size() + img.pixels.size() * 12);
  for (int y = img.height - 1; y >= 0; --y)  // PFM stores the bottom row first
    for (int x = 0; x < img.width; ++x) {
      const RGB& p = img.at(x, y);
      appendFloatLE(out, p.r);
      appendFloatLE(out, p.g);
      appendFloatLE(out, p.b);
    }
  return out;
}

void appendBytes(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data), size_t(size));
}

std::string encodePng(const std::string& path, const Image& img, float exposureStops) {
  const float scale = std::exp2(exposureStops);
  std::vector<unsigned char> bytes(img.pixels.size() * 3);
  for (size_t i = 0; i < img.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      float v = img.pixels[i][c] * scale;
      v = std::isnan(v) ? 0.f : clampf(v, 0.f, 1.f);
      bytes[3 * i + size_t(c)] = (unsigned char)std::lround(srgbEncode(v) * 255.f);
    }
  std::string out;
  if (!stbi_write_png_to_func(appendBytes, &out, img.width, img.height, 3, bytes.data(), img.width * 3))
    throw fileError(path, "cannot encode PNG");
  return out;
}

// ---- file access ----

// ---- decoders ----

Image decodeExr(const std::string& path, const std::string& bytes) {
  try {
    Imf::StdISStream stream;
    stream.str(bytes);
    Imf::InputFile file(stream);
    const Imath::Box2i dw = file.header().dataWindow();
    const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
    if (w <= 0 || h <= 0 || w > kMaxDimension || h > kMaxDimension || w * h > kMaxPixels)
      throw fileError(path, "unsupported EXR data window " + std::to_string(w) + "x" + std::to_string(h));
    for (const char* name : {"R", "G", "B"}) {
      const Imf::Channel* ch = file.header().channels().findChannel(name);
      if (!ch) throw fileError(path, std::string("EXR has no channel '") + name + "'");
      if (ch->xSampling != 1 || ch->ySampling != 1)
        throw fileError(path, std::string("EXR channel '") + name + "' is subsampled");
    }
    Image img(static_cast<int>(w), static_cast<int>(h));
    // Slice::Make offsets the base by the data window origin without out-of-range pointers;
    // the library converts half/uint channels to FLOAT for us.
    char* base = reinterpret_cast<char*>(img.pixels.data());
    const size_t xStride = sizeof(RGB), yStride = sizeof(RGB) * size_t(w);
    Imf::FrameBuffer fb;
    fb.insert("R", Imf::Slice::Make(Imf::FLOAT, base + 0 * sizeof(float), dw, xStride, yStride));
    fb.insert("G", Imf::Slice::Make(Imf::FLOAT, base + 1 * sizeof(float), dw, xStride, yStride));
    fb.insert("B", Imf::Slice::Make(Imf::FLOAT, base + 2 * sizeof(float), dw, xStride, yStride));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    return img;
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw fileError(path, "cannot read EXR: " + oneLine(e.what()));
  }
}

bool isSpace(char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; }

// Next whitespace-delimited header token starting at pos; pos ends just past the token.
std::string_view nextToken(std::string_view s, size_t& pos) {
  while (pos < s.size() && isSpace(s[pos])) ++pos;
  const size_t start = pos;
  while (pos < s.size() && !isSpace(s[pos]) && pos - start < 64) ++pos;
  return s.substr(start, pos - start);
}

template <typename T>
bool parseNumber(std::string_view tok, T& out) {
  if (tok.empty()) return false;
  auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  return ec == std::errc() && end == tok.data() + tok.size();
}

Image decodePfm(const std::string& path, std::string_view s) {
  if (s.size() < 3 || s[0] != 'P' || (s[1] != 'F' && s[1] != 'f') || !isSpace(s[2]))
    throw fileError(path, "not a PFM file (expected 'PF' or 'Pf' header)");
  const int channels = s[1] == 'F' ? 3 : 1;
  size_t pos = 2;
  int64_t w = 0, h = 0;
  float scale = 0.f;
  if (!parseNumber(nextToken(s, pos), w) || !parseNumber(nextToken(s, pos), h))
    throw fileError(path, "malformed PFM header: bad width/height");
  if (w <= 0 || h <= 0 || w > kMaxDimension || h > kMaxDimension || w * h > kMaxPixels)
    throw fileError(path, "unsupported PFM size " + std::to_string(w) + "x" + std::to_string(h));
  if (!parseNumber(nextToken(s, pos), scale) || !std::isfinite(scale) || scale == 0.f)
    throw fileError(path, "malformed PFM header: bad scale");
  // Exactly one whitespace byte separates the header from the raster.
  if (pos >= s.size() || !isSpace(s[pos])) throw fileError(path, "truncated PFM header");
  ++pos;
  const size_t needed = size_t(w) * size_t(h) * size_t(channels) * 4;
  if (s.size() - pos < needed)
    throw fileError(
        path, "truncated PFM data: " + std::to_string(s.size() - pos) + " of " + std::to_string(needed) + " bytes");
  const bool littleEndian = scale < 0.f;
  const unsigned char* p = reinterpret_cast<const unsigned char*>(s.data() + pos);
  auto nextFloat = [&]() {
    uint32_t u = 0;
    for (int i = 0; i < 4; ++i) u |= uint32_t(p[littleEndian ? i : 3 - i]) << (8 * i);
    p += 4;
    float v;
    std::memcpy(&v, &u, 4);
    return v;
  };
  Image img(static_cast<int>(w), static_cast<int>(h));
  for (int row = 0; row < img.height; ++row)  // first stored row is the bottom one
    for (int x = 0; x < img.width; ++x) {
      RGB& px = img.at(x, img.height - 1 - row);
      if (channels == 3) {
        px.r = nextFloat();
        px.g = nextFloat();
        px.b = nextFloat();
      } else {
        px = rgb(nextFloat());
      }
    }
  return img;
}

}  // namespace

float srgbEncode(float linear) {
  if (linear <= 0.0031308f) return 12.92f * linear;
  return 1.055f * std::pow(linear, 1.f / 2.4f) - 0.055f;
}

float srgbDecode(float encoded) {
  if (encoded <= 0.04045f) return encoded / 12.92f;
  return std::pow((encoded + 0.055f) / 1.055f, 2.4f);
}

std::string lowerExtension(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  for (char& c : ext) c = char(std::tolower((unsigned char)c));
  return ext;
}

void writeImage(const std::string& path, const Image& img, float exposureStops) {
  const std::string ext = lowerExtension(path);
  if (ext != ".exr" && ext != ".pfm" && ext != ".png")
    throw fileError(path, "unknown image extension '" + ext + "' (use .exr, .pfm or .png)");
  checkImage(path, img);
  std::string bytes;
  if (ext == ".exr")
    bytes = encodeExr(path, img);
  else if (ext == ".pfm")
    bytes = encodePfm(img);
  else
    bytes = encodePng(path, img, exposureStops);
  writeFileAtomic(path, bytes);
}

Image readImage(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext != ".exr" && ext != ".pfm" && ext != ".hdr")
    throw fileError(path, "cannot read image extension '" + ext + "' (use .exr, .pfm or .hdr)");
  const std::string bytes = readWholeFile(path);
  if (ext == ".hdr") {  // Radiance RGBE, through stb_image
    int w = 0, h = 0, n = 0;
    float* data = stbi_loadf_from_memory(reinterpret_cast<const stbi_uc*>(bytes.data()), int(bytes.size()), &w, &h, &n, 3);
    if (!data)
      throw fileError(path, std::string("not a Radiance HDR image: ") + (stbi_failure_reason() ? stbi_failure_reason() : "unknown error"));
    Image img;
    try {
      img = Image(w, h);
    } catch (const std::bad_alloc&) {
      stbi_image_free(data);
      throw fileError(path, "out of memory while reading");
    }
    for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = RGB{data[3 * i], data[3 * i + 1], data[3 * i + 2]};
    stbi_image_free(data);
    return img;
  }
  try {
    return ext == ".exr" ? decodeExr(path, bytes) : decodePfm(path, bytes);
  } catch (const std::bad_alloc&) {
    throw fileError(path, "out of memory while reading");
  }
}

}  // namespace plc
