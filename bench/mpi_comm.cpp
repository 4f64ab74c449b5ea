// The communication of a distributed render, measured (docs/distributed.md, "Scale"): run as
// `mpirun -n 2 build/bench/plc_mpi_comm` (2 or more ranks). For 512x512 and 1920x1080 it times
//  - what plc does per pass: rank 1 sends its float RGB pass image to rank 0 (MPI_Send);
//  - the alternative of combining film sums: MPI_Reduce of a double RGB film to rank 0, and
//    MPI_Reduce_scatter_block plus a gather (the bandwidth-optimal form for many ranks);
//  - rank 0's own work per received pass, adding it to the double film;
// each the median of 15 repetitions after 3 warm-ups. Prints one JSON line per size.
#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <vector>

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

template <class F>
double timeIt(F f) {
  std::vector<double> t;
  for (int i = 0; i < 18; ++i) {
    MPI_Barrier(MPI_COMM_WORLD);
    double t0 = MPI_Wtime();
    f();
    MPI_Barrier(MPI_COMM_WORLD);
    if (i >= 3) t.push_back(MPI_Wtime() - t0);
  }
  return median(t);
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size < 2) {
    if (rank == 0) std::fprintf(stderr, "plc_mpi_comm: run with mpirun -n 2 (or more)\n");
    MPI_Finalize();
    return 2;
  }
  const int sizes[2][2] = {{512, 512}, {1920, 1080}};
  for (const auto& s : sizes) {
    size_t n = size_t(s[0]) * size_t(s[1]) * 3;
    std::vector<float> image(n, 0.5f);
    std::vector<double> film(n, 0.25), sum(rank == 0 ? n : 0);
    double send = timeIt([&] {
      if (rank == 1) MPI_Send(image.data(), int(n), MPI_FLOAT, 0, 7, MPI_COMM_WORLD);
      if (rank == 0) MPI_Recv(image.data(), int(n), MPI_FLOAT, 1, 7, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    });
    double reduce = timeIt([&] {
      MPI_Reduce(film.data(), rank == 0 ? sum.data() : nullptr, int(n), MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
    });
    size_t block = (n + size_t(size) - 1) / size_t(size);
    std::vector<double> padded(block * size_t(size), 0.25), part(block), all(rank == 0 ? block * size_t(size) : 0);
    double scatter = timeIt([&] {
      MPI_Reduce_scatter_block(padded.data(), part.data(), int(block), MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
      MPI_Gather(part.data(), int(block), MPI_DOUBLE, rank == 0 ? all.data() : nullptr, int(block), MPI_DOUBLE, 0,
                 MPI_COMM_WORLD);
    });
    // Rank 0's own work per received pass: adding the float image into the double film.
    std::vector<double> acc(n, 0.0);
    double add = timeIt([&] {
      if (rank == 0)
        for (size_t i = 0; i < n; ++i) acc[i] += double(image[i]);
    });
    if (rank == 0)
      std::printf("{\"width\": %d, \"height\": %d, \"ranks\": %d, \"float_image_bytes\": %zu, \"send_float_image_s\": %.6f, "
                  "\"add_to_film_s\": %.6f, \"double_film_bytes\": %zu, \"reduce_double_film_s\": %.6f, "
                  "\"reduce_scatter_gather_s\": %.6f}\n",
                  s[0], s[1], size, n * sizeof(float), send, add, n * sizeof(double), reduce, scatter);
  }
  MPI_Finalize();
  return 0;
}
