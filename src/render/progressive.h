#pragma once
// The progressive loop: renders passes until the pass count or the time budget is reached,
// averaging whole passes into a Film.
#include <functional>

#include "render/film.h"
#include "render/pass_renderer.h"

namespace plc {

struct StopCondition {
  int passes = 0;        // > 0: stop after this many passes (counting those already in the film)
  double seconds = 0.0;  // > 0: stop before a pass that would end past this wall time
  // Checked before each pass: true stops the loop (an interrupt); the pass in flight finishes.
  std::function<bool()> interrupted;
};

struct PassEvent {
  int pass = 0;          // passes done
  int totalPasses = 0;   // 0 if unknown (time-limited)
  double elapsed = 0.0;  // seconds since the start
  double eta = -1.0;     // seconds left, -1 if unknown
  double mraysPerSecond = 0.0;
  uint64_t rays = 0;     // all rays so far
};

struct ProgressiveResult {
  int passes = 0;  // passes in the film (with those it held at the start)
  bool interrupted = false;
  double seconds = 0.0;
  uint64_t rays = 0;
  uint64_t nonFinite = 0;  // NaN/infinite samples dropped
};

// The event after a pass: res as it stands (res.passes done, first of them already in the
// film at the start), the ETA from the mean pass time and the stop condition.
PassEvent passEvent(const ProgressiveResult& res, int first, const StopCondition& stop);

// onPass runs after every pass with the film as it stands; its own time is not counted
// as render time (elapsed, --time). A film that already holds passes (a resumed render)
// continues with the next pass index, so the result is the same as an uninterrupted run.
ProgressiveResult renderProgressive(PassRenderer& renderer, Film& film, const StopCondition& stop,
                                    const std::function<void(const PassEvent&, const Film&)>& onPass = {});

}  // namespace plc
