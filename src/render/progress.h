#pragma once
// Progress on stderr: a bar that redraws in place on a terminal, plain lines otherwise.
#include <chrono>

#include "render/progressive.h"

namespace plc {

class ProgressReporter {
 public:
  explicit ProgressReporter(bool quiet);
  void update(const PassEvent& ev);
  void finish();

 private:
  bool m_quiet;
  bool m_tty;
  bool m_drawn = false;
  std::chrono::steady_clock::time_point m_lastPrint;
};

}  // namespace plc
