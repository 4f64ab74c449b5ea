#include "render/progressive.h"

#include <algorithm>
#include <chrono>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace plc {

PassEvent passEvent(const ProgressiveResult& res, int first, const StopCondition& stop) {
  PassEvent ev;
  ev.pass = res.passes;
  ev.totalPasses = stop.passes > 0 ? stop.passes : 0;
  ev.elapsed = res.seconds;
  double perPass = res.seconds / std::max(1, res.passes - first);
  if (stop.passes > 0) ev.eta = perPass * (stop.passes - res.passes);
  if (stop.seconds > 0) ev.eta = std::max(0.0, stop.seconds - res.seconds);
  if (stop.passes > 0 && stop.seconds > 0)
    ev.eta = std::min(perPass * (stop.passes - res.passes), std::max(0.0, stop.seconds - res.seconds));
  ev.mraysPerSecond = res.seconds > 0 ? double(res.rays) / res.seconds * 1e-6 : 0.0;
  ev.rays = res.rays;
  return ev;
}

ProgressiveResult renderProgressive(PassRenderer& renderer, Film& film, const StopCondition& stop,
                                    const std::function<void(const PassEvent&, const Film&)>& onPass) {
  using Clock = std::chrono::steady_clock;
  auto start = Clock::now();
  double paused = 0.0;  // time spent in onPass (writing images, logging) is not render time
  auto seconds = [&] { return std::chrono::duration<double>(Clock::now() - start).count() - paused; };
  ProgressiveResult res;
  double longestPass = 0.0;
  const int first = film.passes();
  res.passes = first;
  for (int pass = first;; ++pass) {
    if (stop.passes > 0 && pass >= stop.passes) break;
    if (stop.interrupted && stop.interrupted()) {
      res.interrupted = true;
      break;
    }
    // Keep whole passes: skip a pass that would likely end past the budget (never the first).
    if (stop.seconds > 0 && pass > first && seconds() + longestPass > stop.seconds) break;
    double t0 = seconds();
    PassResult r = renderer.renderPass(pass);
    longestPass = std::max(longestPass, seconds() - t0);
    film.addPass(r.image);
    res.passes = pass + 1;
    res.rays += r.rays;
    res.nonFinite += r.nonFinite;
    r = PassResult{};
#if defined(__GLIBC__)
    // An iteration frees its VPLs and trees whole; hand the pages back so that worker-thread
    // arenas do not keep growing the process from one iteration to the next.
    malloc_trim(0);
#endif
    res.seconds = seconds();
    if (onPass) {
      PassEvent ev = passEvent(res, first, stop);
      auto t1 = Clock::now();
      onPass(ev, film);
      paused += std::chrono::duration<double>(Clock::now() - t1).count();
    }
  }
  return res;
}

}  // namespace plc
