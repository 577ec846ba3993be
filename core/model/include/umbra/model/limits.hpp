#pragma once
// Every stated input limit in one place. The scenario reader checks the limits of a scenario where
// input enters, before anything is allocated; the readers of the lower targets (TLE, CCSDS, meshes)
// check the file-size limit themselves, so a caller that bypasses the scenario is held to it too.
// The limits of what a request or a run asks for (samples per cell given with the request, the
// totals over every panel, step and spacecraft) are checked by check_limits
// (umbra/scenario/cost.hpp) inside the library functions that do the work: solve_instant,
// InstantSolver::solve, compare_instant, StepRunner (so run_to_files) and the render's
// StepRenderer. No front end checks them again.

#include <cstdint>

namespace umbra {

struct Limits {
  static constexpr long long kMaxCellsPerPanel = 4096LL * 4096LL;  ///< 16.8 M cells (M x N)
  /// One side may be long (up to 65536) as long as M x N stays within kMaxCellsPerPanel.
  static constexpr int kMaxCellsPerSide = 65536;
  /// A panel's solar cells when they are a grid of their own (electrical.solar_cells Nu x Nv):
  /// 1 M, thirty times the 32 800 cells of one of the ISS's solar array wings.
  static constexpr long long kMaxSolarCellsPerPanel = 1LL << 20;
  static constexpr int kMaxSamplesPerCell = 16;                ///< k: k x k samples
  static constexpr long long kMaxSamplesPerPanel = 1LL << 28;  ///< cells * k^2
  static constexpr long long kMaxTriangles = 20'000'000;
  static constexpr int kMaxPanels = 256;
  static constexpr std::uintmax_t kMaxFileBytes = 1ULL << 30;  ///< every input file
  static constexpr long long kMaxSteps = 10'000'000;           ///< time steps of one run
  static constexpr int kMaxSpacecraft = 64;
  /// A constellation's members: from one template, so the scenario stays small however many fly.
  static constexpr int kMaxConstellationSpacecraft = 4096;
  static constexpr int kMaxSunDiskSamples = 1024;  ///< directions over the solar disk per step
  /// Ray samples per m^2 of a receiver (solver.face_samples_per_m2): 1e6 is a 1 mm pitch.
  static constexpr double kMaxFaceSamplesPerM2 = 1e6;
  static constexpr int kMaxEarthDirections = 4096;  ///< quadrature directions over the Earth cap per step
  /// Nodes of an Earth albedo/emissivity map (a global 0.25 deg grid is 721 x 1440 = 1.04 M).
  static constexpr long long kMaxEarthGridNodes = 1LL << 22;
  static constexpr int kMaxJsonDepth = 64;  ///< arrays and objects nested in one JSON document (scenario, request)

  // Totals of one solve: one instant of the spacecraft asked (snapshot, compare, render), or one
  // step of a run over all its spacecraft. Each per-panel and per-scenario limit above can be met
  // while their product is absurd (256 panels of 4096 x 4096 cells seen through a 64-direction
  // solar disk: 2.7e11 rays), so the work and memory of one solve are bounded in total too.
  /// Panel rays of the ray tracer: cells over all panels x k^2 x sun-disk directions (4.3e9: 15 to
  /// 30 s of one core at the 150 to 300 Mrays/s of BENCHMARKS.md's ray step).
  static constexpr long long kMaxRaysPerSolve = 1LL << 32;
  /// Receiver samples (solver.face_samples_per_m2 over every body face and panel side) x sun-disk
  /// directions, when faces are solved: the same budget as the panels' rays.
  static constexpr long long kMaxFaceSamplesPerSolve = 1LL << 32;
  /// Per-cell results held at once when cells are asked: 67 M cells, 512 MiB of lit fractions
  /// (four panels at kMaxCellsPerPanel).
  static constexpr long long kMaxCellsPerSolve = 1LL << 26;

  // Totals of one run (every spacecraft, every step still to solve).
  /// Per-cell results a run computes when it asks for cells (a power model's panels): steps x
  /// cells, 1.1e12 (a year at 60 s steps with 2 M cells per step).
  static constexpr long long kMaxCellStepsPerRun = 1LL << 40;
  /// The CSV files of one run (timeseries, faces, srp, strings): 1 TiB.
  static constexpr std::uint64_t kMaxRunOutputBytes = 1ULL << 40;

  // Pictures (umbra render, the report, the service's render), checked by the output library's
  // StepRenderer and parse_size; the frames by `umbra render --frames`, which renders them.
  static constexpr int kMinImageSide = 16;              ///< pixels
  static constexpr int kMaxImageSide = 8192;            ///< pixels
  static constexpr int kMaxPixelSamples = 8;            ///< s: s x s samples per pixel
  static constexpr long long kMaxRenderFrames = 10000;  ///< a year at 60 s is 525 601 steps: --every thins them
  /// srp.bounces: three capture over 99 % of the reflected part on GNSS-like bodies; a dish
  /// interior may want a few more. Each bounce traces at most one ray per reflected ray.
  static constexpr int kMaxSrpBounces = 8;
  /// The SRP table's finest grid step [deg]: 721 x 361 directions.
  static constexpr double kMinSrpTableStepDeg = 0.5;
};

}  // namespace umbra
