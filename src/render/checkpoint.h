#pragma once
// Checkpoints of a progressive render: the film's sums and pass count, the options that shape
// the image, and a hash of the scene files. Passes are seeded by their index, so a render
// resumed from a checkpoint continues with the next pass and ends bit for bit where an
// uninterrupted run would.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace plc {

struct Checkpoint {
  std::string scenePath;
  uint64_t sceneHash = 0;
  nlohmann::json options;  // what shapes the image (integrator, seed, spp, resolution, ...)
  int passes = 0;
  int width = 0, height = 0;
  std::vector<double> sums;     // width * height * 3
  std::vector<double> cutSums;  // the cut-size AOV's, or empty
};

// Atomic: temporary file, fsync, rename. Throws plc::Error naming path.
void writeCheckpoint(const std::string& path, const Checkpoint& c);
// Throws plc::Error naming path on a missing, truncated or foreign file.
Checkpoint readCheckpoint(const std::string& path);

// FNV-1a over the contents of the files (and their count), for "the scene changed".
uint64_t hashFiles(const std::vector<std::string>& files);

}  // namespace plc
