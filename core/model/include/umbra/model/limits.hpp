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
  static constexpr int kMaxJsonDepth = 64;  ///< arrays and objects nested in one JSON document (scenario, request)
};

}  // namespace umbra
