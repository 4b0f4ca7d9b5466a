// Strong scaling of the lattice step over MPI ranks (doc/performance.md):
// the model of benchmark_model.h (N x N x 1, elastic) shared among the ranks
// of MPI_COMM_WORLD (LatticeDynamics::set_communicator()), one thread per
// rank, stepped (LatticeDynamics::step_deferred(), the simulator's step) REPS
// times STEPS steps after a warm-up. Rank 0 prints one
// JSON line per repetition (ranks, N, bars, seconds per step, bar updates
// per second) and the median; benchmarks/run.sh runs it with mpirun -np 1
// and -np 2 and benchmarks/report.py prints the speed-up.
//
// Usage: mpirun -np R mpi_step_benchmark N [STEPS [REPS]]

#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "benchmark_model.h"

int
main(int argc, char **argv)
{
  // Threads within a rank: only the master thread calls MPI.
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (argc < 2)
  {
    if (rank == 0)
      std::fprintf(stderr, "usage: mpi_step_benchmark N [STEPS [REPS]]\n");
    MPI_Finalize();
    return 2;
  }
  const unsigned int n     = std::atoi(argv[1]);
  const int          steps = argc > 2 ? std::atoi(argv[2]) : 100;
  const int          reps  = argc > 3 ? std::atoi(argv[3]) : 5;

  benchmark_model::Model model(n, 0.0);
  auto                  &dyn = model.dynamics;
  dyn.set_n_threads(1);
  dyn.set_communicator(MPI_COMM_WORLD);
  for (int s = 0; s < 10; ++s) // warm up
    dyn.step(model.grip_displacement);
  const std::size_t damaged_before = model.n_damaged();

  const double        bars = model.lattice.n_bars();
  std::vector<double> per_step, mpi_per_step;
  for (int r = 0; r < reps; ++r)
  {
    MPI_Barrier(MPI_COMM_WORLD);
    const double t0 = MPI_Wtime(), c0 = dyn.communication_seconds();
    for (int k = 0; k < steps; ++k)
      dyn.step_deferred(model.grip_displacement);
    MPI_Barrier(MPI_COMM_WORLD);
    per_step.push_back((MPI_Wtime() - t0) / steps);
    mpi_per_step.push_back((dyn.communication_seconds() - c0) / steps);
    if (rank == 0)
      std::printf("{\"ranks\": %d, \"N\": %u, \"bars\": %.0f, "
                  "\"seconds_per_step\": %.6e, \"bar_updates_per_s\": %.4e, "
                  "\"mpi_seconds_per_step\": %.3e}\n",
                  size,
                  n,
                  bars,
                  per_step.back(),
                  bars / per_step.back(),
                  mpi_per_step.back());
  }
  int damaged_while_timed = model.n_damaged() != damaged_before;
  MPI_Allreduce(
    MPI_IN_PLACE, &damaged_while_timed, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (damaged_while_timed)
  {
    if (rank == 0)
      std::fprintf(stderr,
                   "mpi_step_benchmark: bars were damaged while timed, the "
                   "rate is not the elastic one\n");
    MPI_Finalize();
    return 1;
  }
  std::sort(per_step.begin(), per_step.end());
  std::sort(mpi_per_step.begin(), mpi_per_step.end());
  const double median     = per_step[per_step.size() / 2];
  const double mpi_median = mpi_per_step[mpi_per_step.size() / 2];
  if (rank == 0)
    std::printf("{\"ranks\": %d, \"N\": %u, \"bars\": %.0f, \"median\": true, "
                "\"seconds_per_step\": %.6e, \"bar_updates_per_s\": %.4e, "
                "\"mpi_seconds_per_step\": %.3e}\n",
                size,
                n,
                bars,
                median,
                bars / median,
                mpi_median);
  MPI_Finalize();
  return 0;
}
