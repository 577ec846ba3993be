#pragma once
// Every stated input limit in one place. The scenario reader checks them where input enters,
// before anything is allocated; the readers of the lower targets (TLE, CCSDS, meshes) check the
// file-size limit themselves, so a caller that bypasses the scenario is held to it too.

#include <cstdint>

namespace umbra {

struct Limits {
  static constexpr long long kMaxCellsPerPanel = 4096LL * 4096LL;  ///< 16.8 M cells (M x N)
  /// One side may be long (up to 65536) as long as M x N stays within kMaxCellsPerPanel.
  static constexpr int kMaxCellsPerSide = 65536;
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
  /// srp.bounces: three capture over 99 % of the reflected part on GNSS-like bodies; a dish
  /// interior may want a few more. Each bounce traces at most one ray per reflected ray.
  static constexpr int kMaxSrpBounces = 8;
  /// The SRP table's finest grid step [deg]: 721 x 361 directions.
  static constexpr double kMinSrpTableStepDeg = 0.5;
};

}  // namespace umbra
