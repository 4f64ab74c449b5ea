#pragma once
// Helpers for the libFuzzer targets: inputs become files in a private temp folder, since the
// loaders read files as a user's scene would be read.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/error.h"
#include "scene/scene_loader.h"

namespace plc::fuzz {

inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("plc-fuzz-" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::string put(const std::string& name, const std::string& bytes) {
  std::string path = (scratch() / name).string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f) {
    std::fwrite(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
  }
  return path;
}

// Loads a scene file; plc::Error is the expected answer to bad input. Anything else (another
// exception, a crash, a sanitizer report) escapes to libFuzzer as the bug it is.
inline void loadOrError(const std::string& path, bool strict = false) {
  try {
    LoadedScene s = loadScene(path, strict);
    (void)s;
  } catch (const Error&) {
  }
}

}  // namespace plc::fuzz
