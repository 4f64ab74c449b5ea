#include "dist/distributed.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <chrono>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <thread>
#include <type_traits>

#include "core/error.h"

#if defined(PLC_HAVE_MPI)
#include <mpi.h>
#endif

namespace plc::dist {
namespace {

World g_world;
[[maybe_unused]] bool g_mpi = false;  // MPI_Init was called

using Clock = std::chrono::steady_clock;

}  // namespace

const World& world() { return g_world; }

#if !defined(PLC_HAVE_MPI)

void init(int&, char**&) {
  // Started as one of several ranks by a plc without MPI: each process would render the
  // whole image alone and overwrite the others' outputs. Refuse.
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    const char* n = std::getenv(v);
    if (n && std::atoi(n) > 1) {
      std::fprintf(stderr, "plc: error: started by mpirun (%s=%s) but built without MPI: install libopenmpi-dev and rebuild\n", v, n);
      std::exit(2);
    }
  }
}
void finalize() {}
void abortJob(int) {}

DistributedResult renderDistributed(PassRenderer&, Film&, const StopCondition&, const ExtrasFn&, const PassFn&, int,
                                    const std::function<void(const Film&)>&) {
  throw Error("this plc was built without MPI");
}

#else

namespace {

// Launched by mpirun (Open MPI, or a PMIx / PMI launcher such as srun or MPICH's hydra).
bool launchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

enum Tag : int { kRequest = 1, kIndex = 2, kPass = 3, kDone = 4 };

// Passes on the wire: this header, then the data. One pass (count 1): its float image and,
// if any, its cut-size image's floats; a block of consecutive passes (--mpi-batch): the
// double sums of their images.
struct PassHeader {
  int32_t first = 0, count = 1, width = 0, height = 0, hasCut = 0;
  uint64_t rays = 0, nonFinite = 0;
  IterationStats stats;  // one pass's, or the block's (sums; the last pass's sizes and clamp)
};
static_assert(std::is_trivially_copyable_v<PassHeader>, "sent as bytes");
static_assert(sizeof(RGB) == 3 * sizeof(float), "images are sent as floats");

// A pass, or a block of consecutive passes, that reached rank 0.
struct Received {
  int count = 1;
  PassResult pass;           // count 1: the image
  std::vector<double> sums;  // count > 1: the images' sums, as Film keeps them
  PassExtras extras;
  int rank = 0;
};

std::vector<char> packHeader(const PassHeader& h, size_t payload) {
  if (sizeof h + payload > size_t(INT_MAX)) throw Error("a pass image is too large to send in one MPI message");
  std::vector<char> buf(sizeof h + payload);
  std::memcpy(buf.data(), &h, sizeof h);
  return buf;
}

std::vector<char> packPass(int index, const PassResult& r, const PassExtras& e) {
  PassHeader h;
  h.first = index;
  h.width = r.image.width;
  h.height = r.image.height;
  h.hasCut = e.aov.pixels.empty() ? 0 : 1;
  h.rays = r.rays;
  h.nonFinite = r.nonFinite;
  h.stats = e.stats;
  size_t img = r.image.pixels.size() * sizeof(RGB), cut = e.aov.pixels.size() * sizeof(RGB);
  std::vector<char> buf = packHeader(h, img + cut);
  if (img) std::memcpy(buf.data() + sizeof h, r.image.pixels.data(), img);
  if (cut) std::memcpy(buf.data() + sizeof h + img, e.aov.pixels.data(), cut);
  return buf;
}

Received unpack(const std::vector<char>& buf, int rank, int& first) {
  PassHeader h;
  if (buf.size() < sizeof h) throw Error("MPI: a pass message is too short");
  std::memcpy(&h, buf.data(), sizeof h);
  Received r;
  r.rank = rank;
  r.count = h.count;
  first = h.first;
  r.pass.rays = h.rays;
  r.pass.nonFinite = h.nonFinite;
  r.extras.stats = h.stats;
  size_t pixels = size_t(h.width) * size_t(h.height);
  if (h.count > 1) {
    r.sums.resize(pixels * 3);
    if (buf.size() != sizeof h + r.sums.size() * sizeof(double)) throw Error("MPI: a block message has the wrong size");
    std::memcpy(r.sums.data(), buf.data() + sizeof h, r.sums.size() * sizeof(double));
    return r;
  }
  r.pass.image = Image(h.width, h.height);
  size_t img = pixels * sizeof(RGB);
  if (buf.size() != sizeof h + img * (h.hasCut ? 2 : 1)) throw Error("MPI: a pass message has the wrong size");
  std::memcpy(r.pass.image.pixels.data(), buf.data() + sizeof h, img);
  if (h.hasCut) {
    r.extras.aov = Image(h.width, h.height);
    std::memcpy(r.extras.aov.pixels.data(), buf.data() + sizeof h + img, img);
  }
  return r;
}

// Sleeps between polls, from 20 us up to 2 ms while nothing comes: Open MPI's blocking calls
// spin, which would take a core from the render threads. A poll every 200 us still cost rank
// 0 about 4% of a core (measured with top); idle at 2 ms it is a fraction of a percent, and a
// request waits at most that long, against passes of a tenth of a second and more.
class Backoff {
 public:
  void wait() {
    std::this_thread::sleep_for(std::chrono::microseconds(m_us));
    m_us = std::min(m_us * 2, 2000);
  }
  void reset() { m_us = 20; }

 private:
  int m_us = 20;
};

// Waits for a request to complete without spinning a core.
void waitGently(MPI_Request& req) {
  int done = 0;
  Backoff b;
  for (;;) {
    MPI_Test(&req, &done, MPI_STATUS_IGNORE);
    if (done) return;
    b.wait();
  }
}

// Rank 0's bookkeeping, shared by its render loop and its communication thread.
struct Coordinator {
  std::mutex mutex;
  int next = 0;           // the next index to hand out
  int limit = 0;          // > 0: no index at or beyond it
  bool closed = false;    // hand out nothing more (an interrupt)
  std::map<int, Received> ready;  // finished passes (by first index) not yet in the film
  int handed = 0;         // indices handed out (to any rank)

  // Up to `want` consecutive indices from the returned first one; count 0: none left.
  int take(int want, int& count) {
    std::lock_guard<std::mutex> lock(mutex);
    count = 0;
    if (closed || (limit > 0 && next >= limit) || want < 1) return -1;
    count = limit > 0 ? std::min(want, limit - next) : want;
    handed += count;
    int first = next;
    next += count;
    return first;
  }
  void close() {
    std::lock_guard<std::mutex> lock(mutex);
    closed = true;
  }
  void deliver(int first, Received r) {
    std::lock_guard<std::mutex> lock(mutex);
    ready.emplace(first, std::move(r));
  }
};

}  // namespace

void init(int& argc, char**& argv) {
  if (!launchedByMpi()) return;
  int provided = 0;
  // Rank 0 talks to the others from one thread while its render loop runs: only one thread
  // calls MPI at a time.
  MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
  g_mpi = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &g_world.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_world.size);
  if (provided < MPI_THREAD_SERIALIZED && g_world.size > 1) {
    if (g_world.rank == 0) std::fprintf(stderr, "plc: error: this MPI library does not support MPI_THREAD_SERIALIZED\n");
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
}

void finalize() {
  if (g_mpi) MPI_Finalize();
  g_mpi = false;
}

void abortJob(int code) {
  if (g_mpi && g_world.size > 1) MPI_Abort(MPI_COMM_WORLD, code);
}

DistributedResult renderDistributed(PassRenderer& renderer, Film& film, const StopCondition& stop,
                                    const ExtrasFn& extras, const PassFn& onPass, int batch,
                                    const std::function<void(const Film&)>& onInterrupt) {
  const World& w = g_world;
  batch = std::max(1, batch);
  DistributedResult out;
  // A common start: every rank has loaded the scene and set up its renderer.
  MPI_Barrier(MPI_COMM_WORLD);
  auto start = Clock::now();
  double paused = 0.0;  // rank 0's time in onPass (writing images, logs) is not render time
  auto seconds = [&] { return std::chrono::duration<double>(Clock::now() - start).count() - paused; };
  auto interrupted = [&] { return stop.interrupted && stop.interrupted(); };
  double longest = 0.0;
  int own = 0;
  // A rank starts no pass that would likely end past --time (but always one).
  auto outOfTime = [&] { return stop.seconds > 0 && own > 0 && seconds() + longest > stop.seconds; };
  auto renderOne = [&](int index) {
    double t0 = seconds();
    PassResult r = renderer.renderPass(index);
    longest = std::max(longest, seconds() - t0);
    ++own;
    return r;
  };

  if (w.rank != 0) {
    ProgressiveResult& res = out.progressive;
    for (;;) {
      if (interrupted() || outOfTime()) break;
      // As many passes as fit in the time left (by the longest so far), at most batch.
      // (One pass until a pass has been timed.)
      int want = batch;
      if (stop.seconds > 0) {
        double fit = longest > 0 ? (stop.seconds - seconds()) / longest : 1.0;
        want = own == 0 ? 1 : int(std::clamp(fit, 1.0, double(batch)));
      }
      int reply[2] = {-1, 0};
      MPI_Send(&want, 1, MPI_INT, 0, kRequest, MPI_COMM_WORLD);
      MPI_Request req;
      MPI_Irecv(reply, 2, MPI_INT, 0, kIndex, MPI_COMM_WORLD, &req);
      waitGently(req);
      int first = reply[0], count = reply[1];
      if (count < 1) break;
      std::vector<char> buf;
      if (count == 1) {
        PassResult r = renderOne(first);
        res.passes += 1;
        res.rays += r.rays;
        res.nonFinite += r.nonFinite;
        buf = packPass(first, r, extras ? extras() : PassExtras{});
      } else {
        // A block: its images summed in index order in a film of its own, sent as its sums.
        PassHeader h;
        h.first = first;
        h.count = count;
        h.width = film.width();
        h.height = film.height();
        Film block(film.width(), film.height());
        for (int k = 0; k < count; ++k) {
          PassResult r = renderOne(first + k);
          block.addPass(r.image);
          h.rays += r.rays;
          h.nonFinite += r.nonFinite;
          if (extras) h.stats.add(extras().stats, 1, k + 1);
        }
        res.passes += count;
        res.rays += h.rays;
        res.nonFinite += h.nonFinite;
        const std::vector<double>& sums = block.sums();
        buf = packHeader(h, sums.size() * sizeof(double));
        std::memcpy(buf.data() + sizeof h, sums.data(), sums.size() * sizeof(double));
      }
      MPI_Request sreq;
      MPI_Isend(buf.data(), int(buf.size()), MPI_BYTE, 0, kPass, MPI_COMM_WORLD, &sreq);
      waitGently(sreq);
    }
    int bye = own;
    MPI_Send(&bye, 1, MPI_INT, 0, kDone, MPI_COMM_WORLD);
    res.seconds = seconds();
    out.seconds = res.seconds;
    return out;
  }

  // Rank 0.
  Coordinator co;
  co.next = film.passes();
  co.limit = stop.passes;
  out.passesPerRank.assign(size_t(w.size), 0);
  // The communication thread: answers requests for indices and receives passes, until every
  // other rank has said it is done. It polls with a Backoff.
  // Passes go into the film under filmMutex: the main thread adds them, and on an interrupt
  // the communication thread saves the film at once (see below).
  std::mutex filmMutex;
  std::atomic<bool> quit{false};       // the main thread failed: the communication thread stops
  std::atomic<bool> commFailed{false};  // the communication thread failed (commError says why)
  std::exception_ptr commError;
  bool saved = false;
  std::thread comm([&] {
    try {
      int done = 0;
      Backoff backoff;
      while (done < w.size - 1 && !quit) {
        // mpirun turns an interrupt into SIGTERM to every rank and SIGKILL a second later
        // (its odls_base_sigkill_timeout): save what rank 0 has now, while the passes in
        // flight finish if they are given the time.
        if (!saved && interrupted()) {
          saved = true;
          co.close();
          std::lock_guard<std::mutex> lock(filmMutex);
          if (onInterrupt) onInterrupt(film);
        }
        int flag = 0;
        MPI_Status st;
        MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
        if (!flag) {
          backoff.wait();
          continue;
        }
        backoff.reset();
        if (st.MPI_TAG == kRequest) {
          int want = 0, reply[2];
          MPI_Recv(&want, 1, MPI_INT, st.MPI_SOURCE, kRequest, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
          reply[0] = co.take(want, reply[1]);
          MPI_Send(reply, 2, MPI_INT, st.MPI_SOURCE, kIndex, MPI_COMM_WORLD);
        } else if (st.MPI_TAG == kPass) {
          int bytes = 0;
          MPI_Get_count(&st, MPI_BYTE, &bytes);
          std::vector<char> buf(size_t(std::max(bytes, 0)));
          MPI_Recv(buf.data(), bytes, MPI_BYTE, st.MPI_SOURCE, kPass, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
          int index = -1;
          Received r = unpack(buf, st.MPI_SOURCE, index);
          co.deliver(index, std::move(r));
        } else if (st.MPI_TAG == kDone) {
          int n = 0;
          MPI_Recv(&n, 1, MPI_INT, st.MPI_SOURCE, kDone, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
          ++done;
        }
      }
    } catch (...) {
      commError = std::current_exception();
      commFailed = true;
    }
  });

  ProgressiveResult& res = out.progressive;
  const int first = film.passes();
  res.passes = first;
  // Adds the passes that are next in index order to the film, each with its event.
  auto drain = [&] {
    if (commFailed) std::rethrow_exception(commError);
    std::lock_guard<std::mutex> filmLock(filmMutex);
    for (;;) {
      Received r;
      {
        std::lock_guard<std::mutex> lock(co.mutex);
        auto it = co.ready.find(film.passes());
        if (it == co.ready.end()) return;
        r = std::move(it->second);
        co.ready.erase(it);
      }
      if (r.count == 1) film.addPass(r.pass.image);
      else film.addSums(r.sums, r.count);
      out.passesPerRank[size_t(r.rank)] += r.count;
      res.passes = film.passes();
      res.rays += r.pass.rays;
      res.nonFinite += r.pass.nonFinite;
      res.seconds = seconds();
      if (onPass) {
        PassEvent ev = passEvent(res, first, stop);
        auto t1 = Clock::now();
        onPass(ev, film, r.extras);
        paused += std::chrono::duration<double>(Clock::now() - t1).count();
      }
    }
  };
  try {
    for (;;) {
      drain();
      if (interrupted()) {
        res.interrupted = true;
        co.close();
        break;
      }
      if (outOfTime()) break;
      int count = 0;
      int index = co.take(1, count);  // rank 0's own passes go straight to the film
      if (count < 1) break;
      PassResult r = renderOne(index);
      Received rec;
      rec.pass = std::move(r);
      rec.extras = extras ? extras() : PassExtras{};
      rec.rank = 0;
      co.deliver(index, std::move(rec));
    }
    // Wait for the passes still being rendered elsewhere: every index handed out comes back
    // (a rank that dies ends the whole job), so the film ends with a whole prefix of indices.
    // Then wait for every rank to say it is done (with --time a rank may still take an index
    // that fits in its own time; its pass is added once it is here).
    for (;;) {
      drain();
      if (interrupted() && !res.interrupted) {
        res.interrupted = true;
        co.close();
      }
      {
        std::lock_guard<std::mutex> lock(co.mutex);
        if (film.passes() - first == co.handed) break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    comm.join();
    drain();
  } catch (...) {
    // Stop the communication thread before anyone calls MPI again (MPI_Abort, in main).
    quit = true;
    if (comm.joinable()) comm.join();
    throw;
  }
  out.seconds = seconds();
  res.seconds = out.seconds;
  return out;
}

#endif

}  // namespace plc::dist
