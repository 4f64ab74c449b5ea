#pragma once
// Progressive rendering over MPI ranks (docs/distributed.md). Each iteration (pass) is
// independent and seeded by its index, so ranks can render any of them: rank 0 hands out
// the indices one at a time (ranks of different speed finish together), every rank renders
// what it is given and sends the pass image back, and rank 0 adds the passes to its film in
// index order, as one process would. The film, and so the image, the --log rows, the
// checkpoints and --write-every, are then bit for bit those of a single-process render of the
// same indices.
//
// plc uses MPI only when it was built with it (PLC_HAVE_MPI) and started by mpirun; a plain
// `plc render` is a job of one rank and never touches MPI.
#include <cstdint>
#include <functional>
#include <vector>

#include "render/film.h"
#include "render/lightcuts_renderer.h"
#include "render/pass_renderer.h"
#include "render/progressive.h"

namespace plc::dist {

struct World {
  int rank = 0;
  int size = 1;
};

// Starts MPI when plc was built with it and the process was launched by mpirun (or another
// PMIx / PMI launcher); otherwise the world is one rank. finalize() ends MPI if it was started.
void init(int& argc, char**& argv);
void finalize();
// Ends the whole job at once (an error on one rank): MPI_Abort under MPI, else nothing.
void abortJob(int code);
const World& world();

// What one pass left besides its image: the lightcuts statistics and the AOV image.
struct PassExtras {
  IterationStats stats;
  Image aov;  // the AOV image (--aov); empty unless asked for
};

// Gives a finished pass's extras (called on the rank that rendered it, right after).
using ExtrasFn = std::function<PassExtras()>;
// Called on rank 0 for each pass in index order, after it was added to the film.
using PassFn = std::function<void(const PassEvent&, const Film&, const PassExtras&)>;

struct DistributedResult {
  ProgressiveResult progressive;  // on rank 0: the film's; elsewhere: this rank's own passes
  std::vector<int> passesPerRank; // on rank 0: how many passes each rank rendered
  double seconds = 0.0;           // wall time from the common start to the last pass received
};

// Renders until stop (passes: the film's total; seconds: each rank stops starting passes that
// would end past it; interrupted: checked on every rank, rank 0's also stops the handing out).
// Every rank must call it, with the same renderer settings; only rank 0's film receives passes.
// batch > 1 (--mpi-batch): the other ranks take up to `batch` consecutive indices at a time
// and send the double sums of their images, one message per block: 2/batch of the traffic
// and of rank 0's adds, but the film is then associated differently from a single process's
// (equal within double rounding, not bit for bit), a block's extras carry its summed
// statistics and no cut-size image, and onPass runs once per block.
// onInterrupt runs on rank 0 as soon as an interrupt is seen (from its communication thread,
// with the film locked against the render loop): mpirun kills the ranks a second after it
// forwards an interrupt, before the passes in flight may end, so the film as it stands is
// saved then. A whole batch is rendered before a rank looks at an interrupt.
DistributedResult renderDistributed(PassRenderer& renderer, Film& film, const StopCondition& stop,
                                    const ExtrasFn& extras, const PassFn& onPass, int batch = 1,
                                    const std::function<void(const Film&)>& onInterrupt = {});

}  // namespace plc::dist
