#include "render/progress.h"

#include <fmt/core.h>
#include <unistd.h>

#include <cstdio>
#include <string>

namespace plc {

ProgressReporter::ProgressReporter(bool quiet) : m_quiet(quiet), m_tty(isatty(fileno(stderr)) != 0) {}

void ProgressReporter::update(const PassEvent& ev) {
  if (m_quiet) return;
  auto now = std::chrono::steady_clock::now();
  bool last = ev.totalPasses > 0 && ev.pass >= ev.totalPasses;
  // Plain lines at most once a second (and for the first and last pass) to keep logs short.
  if (!m_tty && ev.pass > 1 && !last && now - m_lastPrint < std::chrono::seconds(1)) return;
  m_lastPrint = now;
  std::string eta = ev.eta >= 0 ? fmt::format("{:.1f}s", ev.eta) : std::string("?");
  std::string passes = ev.totalPasses > 0 ? fmt::format("{}/{}", ev.pass, ev.totalPasses) : fmt::format("{}", ev.pass);
  if (m_tty) {
    double frac = ev.totalPasses > 0 ? double(ev.pass) / ev.totalPasses
                                     : (ev.eta >= 0 && ev.elapsed + ev.eta > 0 ? ev.elapsed / (ev.elapsed + ev.eta) : 0.0);
    int width = 30, filled = int(frac * width + 0.5);
    std::string bar(size_t(filled), '=');
    bar.resize(size_t(width), ' ');
    fmt::print(stderr, "\r[{}] pass {}  {:.1f}s  ETA {}  {:.2f} Mrays/s  ", bar, passes, ev.elapsed, eta, ev.mraysPerSecond);
    m_drawn = true;
  } else {
    fmt::print(stderr, "pass {} elapsed {:.1f}s eta {} {:.2f} Mrays/s\n", passes, ev.elapsed, eta, ev.mraysPerSecond);
  }
  std::fflush(stderr);
}

void ProgressReporter::finish() {
  if (m_drawn) fmt::print(stderr, "\n");
  m_drawn = false;
}

}  // namespace plc
