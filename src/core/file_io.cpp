#include "core/file_io.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/error.h"

namespace plc {

// Writes bytes to a unique temporary beside path, then renames it into place. rename() within
// one directory is atomic on POSIX, so readers see the old file or the new one, never a mix.
void writeFileAtomic(const std::string& path, const std::string& bytes) {
  static std::atomic<unsigned> counter{0};
  const std::string tmp = path + ".tmp." + std::to_string(getpid()) + "." + std::to_string(counter++);
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw fileError(path, "cannot write: " + std::string(std::strerror(errno)));
  bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  ok = ok && std::fflush(f) == 0;
  ok = ok && fsync(fileno(f)) == 0;  // data on disk before the rename makes it visible
  std::string problem = ok ? "" : std::string(std::strerror(errno));
  if (std::fclose(f) != 0 && ok) {
    ok = false;
    problem = std::string(std::strerror(errno));
  }
  if (ok && std::rename(tmp.c_str(), path.c_str()) != 0) {
    ok = false;
    problem = std::string(std::strerror(errno));
  }
  if (!ok) {
    std::remove(tmp.c_str());
    throw fileError(path, "cannot write: " + problem);
  }
}

std::string readWholeFile(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw fileError(path, "cannot open: " + std::string(std::strerror(errno)));
  std::string data;
  char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) data.append(buf, n);
  const bool failed = std::ferror(f);
  const std::string problem = failed ? std::string(std::strerror(errno)) : "";
  std::fclose(f);
  if (failed) throw fileError(path, "cannot read: " + problem);
  return data;
}

}  // namespace plc
