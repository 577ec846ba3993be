#pragma once
// A panel's real solar cells as a grid of their own over the panel, independent of its shadow grid:
// a 3U wing's seven cells under a 70 x 10 shadow grid (electrical.solar_cells in a scenario).
//
// Both grids divide the same rectangle evenly, so along u shadow cell i spans [i Nu, (i + 1) Nu]
// and solar cell k spans [k M, (k + 1) M] in units of length / (M Nu): their overlaps are whole
// numbers of units, so the weights are exact and sum to the solar cell exactly (a fully lit solar
// cell is lit 1, and a solar cell that is one shadow cell takes its fraction to the bit).

#include <iosfwd>
#include <vector>

namespace umbra {

/// How an M x N shadow grid lies over an Nu x Nv grid of solar cells. Each solar cell's lit
/// fraction is the area-weighted mean of the lit fractions of the shadow cells it overlaps, each
/// weighted by the overlap's share of the solar cell's area (both axes separately: the grids are
/// aligned rectangles). That is exact where the solar cells' edges lie on shadow-cell edges
/// (7 cells under 70 x 10) and, for the projection solver's exact per-cell areas, then the exact lit
/// area of each solar cell; a shadow cell cut by a solar cell's edge counts as evenly lit.
class SolarCellGrid {
 public:
  /// Throws std::invalid_argument unless every count is at least 1 and Nu x Nv is within
  /// Limits::kMaxSolarCellsPerPanel.
  SolarCellGrid(int shadow_u, int shadow_v, int solar_u, int solar_v);

  /// The solar cells' lit fractions (index l*Nu + k) from the shadow cells' (index j*M + i), each
  /// clamped to [0, 1] first. `shadow` must hold M x N values; `solar` is resized to Nu x Nv.
  void lit_fractions(const std::vector<double>& shadow, std::vector<double>& solar) const;

  int shadow_u() const { return shadow_u_; }
  int shadow_v() const { return shadow_v_; }
  int solar_u() const { return static_cast<int>(along_u_.size()); }
  int solar_v() const { return static_cast<int>(along_v_.size()); }
  int solar_count() const { return solar_u() * solar_v(); }

 private:
  // One shadow cell under one solar cell along an axis: its index and the overlap in units of the
  // axis' extent / (shadow cells x solar cells), a whole number (a solar cell is M units along u).
  struct Overlap {
    int cell;
    double units;
  };
  // Per solar column (along u) and per solar row (along v), the shadow cells it overlaps.
  std::vector<std::vector<Overlap>> along_u_, along_v_;
  int shadow_u_ = 0, shadow_v_ = 0;
};

std::ostream& operator<<(std::ostream& os, const SolarCellGrid& grid);

}  // namespace umbra
