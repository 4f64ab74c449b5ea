#pragma once
// Whole-file reads and atomic writes (temporary file, fsync, rename), for images, checkpoints
// and anything else that must never be left half-written.
#include <string>

namespace plc {

// Writes bytes to a unique temporary beside path, then renames it over path. Throws
// plc::Error naming path; an existing file at path is untouched on failure.
void writeFileAtomic(const std::string& path, const std::string& bytes);

// The whole file; throws plc::Error naming path.
std::string readWholeFile(const std::string& path);

}  // namespace plc
