#pragma once
// The adaptive mode of EmbreeShadowSolver (RaytraceOptions::adaptive): a coarse lattice of cells
// first, then only the blocks between lattice cells that can hold a shadow edge, all traced with
// the full mode's tile kernel so that every ray is the full mode's.

#include "internal/tile_kernel.hpp"

#include <cstdint>
#include <vector>

namespace umbra::raytrace_internal {

/// The adaptive mode's per-panel scratch, kept across steps so that a step allocates nothing once
/// sizes have settled.
struct AdaptiveScratch {
  std::vector<int> counts;           ///< unblocked samples per cell; valid in traced blocks only
  std::vector<int> lattice;          ///< unblocked samples per lattice cell, (blocks_u + 1) per row
  std::vector<std::uint8_t> traced;  ///< per block: 1 once traced (or queued for it)
  std::vector<int> queue;            ///< blocks to trace this round
  std::vector<int> next;             ///< blocks found for the next round
  std::vector<double> templates;     ///< per block row, the uniform blocks' values (M each)
};

/// Traces one panel in the adaptive mode at lattice pitch `spacing` (a multiple of kTileSide):
/// adds its unblocked samples to job.unblocked and, when job.cell_out is set, writes every cell's
/// lit fraction there, traced and assumed cells alike. Returns the rays it traced or culled one by
/// one (EmbreeShadowSolver::last_ray_count()).
long long trace_adaptive(const TraceSetup& setup, PanelJob& job, int spacing, AdaptiveScratch& scratch);

}  // namespace umbra::raytrace_internal
