#pragma once
// Reading and writing plc::Image files: OpenEXR (float), PFM, Radiance HDR (read only) and
// 8-bit sRGB PNG (write only).
// Every failure is a plc::Error whose one-line message starts with the file's path.
#include <string>

#include "image/image.h"

namespace plc {

// Writes img to path, choosing the format by extension (.exr, .pfm, .png; any case).
// exposureStops scales by 2^stops before the PNG tone step; EXR and PFM stay linear and exact.
// The file is written to a temporary name in the same directory and renamed over path, so a
// failed write never leaves a half-written or missing destination behind.
void writeImage(const std::string& path, const Image& img, float exposureStops = 0.f);

// Reads an .exr (any of half/float/uint channels R, G, B), .pfm (color or grayscale) or
// Radiance .hdr file.
Image readImage(const std::string& path);

// The exact sRGB transfer functions (IEC 61966-2-1), applied to one channel value.
float srgbEncode(float linear);
float srgbDecode(float encoded);

// The path's extension in lowercase with its dot (".exr"), or "" when it has none.
std::string lowerExtension(const std::string& path);

}  // namespace plc
