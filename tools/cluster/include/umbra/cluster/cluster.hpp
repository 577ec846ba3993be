#pragma once
// `umbra run` across a cluster: the same command under `mpirun -n K` (or `srun`) splits the run
// into work units, solves them on every rank (each with oneTBB on its own cores) and merges the
// rows on rank 0 into exactly the files one process writes. Outside an MPI job, or in a build
// without MPI, everything here is the single-process run API.

#include "umbra/scenario/run.hpp"
#include "umbra/scenario/scenario.hpp"

#include <vector>

namespace umbra::cluster {

/// This process's place in the job: rank 0 of 1 unless started by mpirun / srun in an MPI build.
/// The first call initialises MPI (only when the launcher's environment says there is a job, so a
/// plain `umbra run` never touches it); MPI is finalised at exit.
struct World {
  int rank = 0;
  int size = 1;
  bool root() const { return rank == 0; }
};
World world();

/// One unit of work: spacecraft `spacecraft`'s steps [first_step, end_step), solved on `rank`.
struct WorkUnit {
  size_t spacecraft = 0;
  long long first_step = 0;
  long long end_step = 0;
  int rank = 0;
  double cost = 0;  ///< estimated, relative
};

/// The static assignment: units in the order the writer needs them (block by block, spacecraft by
/// spacecraft within a block), each block's units spread over the ranks by estimated cost
/// (rays x steps, the rays of the cells and of the receivers' samples; projection: triangles x
/// (panels + receivers / 2) x steps; steps in the Earth's umbra,
/// found from a few sampled steps of each unit, at 5 %), largest first onto the least loaded rank,
/// carrying the loads from block to block. Every block of a spacecraft that carries state from step
/// to step (SpacecraftConfig::carries_state: a thermal panel, a power_system) is on one rank, chosen
/// by its whole run's cost among those spacecraft; its units count in that rank's load block by
/// block, and the other spacecraft's units fill in around them.
struct Partition {
  long long block_steps = 0;
  std::vector<WorkUnit> units;
  std::vector<double> rank_cost;  ///< estimated cost of each rank's units
};
/// `block_steps` 0: blocks sized so that one block of rows of every spacecraft stays within a few
/// tens of MiB on the writer, and short enough that each rank gets about four units.
Partition partition_run(const Scenario& scenario, SolverMethod method, long long first_step, int ranks,
                        long long block_steps = 0);

/// run_to_files over the world: in a world of one, umbra::run_to_files. In a larger one every rank
/// calls it with the same scenario and request; rank 0 writes the files and returns the result,
/// the other ranks return a result without summary. A rank that fails ends the job with a
/// message naming the rank (MPI_Abort), so no rank waits for a dead one.
RunResult run_to_files(const Scenario& scenario, const RunRequest& request);

}  // namespace umbra::cluster
