#pragma once
// Per-cell detail (paper sections VI-VII): the exact fraction of every cell of a panel's M x N grid
// that a shadow region covers, at a cost that grows with the cells the shadow's boundary crosses
// (about M + N for a compact shadow) plus one pass over the grid, not with M x N polygon clips.

#include "umbra/model/geometry.hpp"

#include <span>
#include <vector>

namespace umbra {

/// Exact coverage of a grid by a region given as oriented closed rings (region on the left: outer
/// rings counter-clockwise, holes clockwise; any number of components).
///
/// Method. In cell units (x = s / cell length, y = t / cell width, so cell (i, j) is the unit square
/// [i, i+1] x [j, j+1]), the winding number at a point is w(x, y) = sum over ring edges crossing the
/// horizontal line at y to the left of x of -sign(dy). Integrating w over cell (i, j) splits into
/// one term per piece of edge inside the row: a piece that lies in column i, from (x0, y0) to
/// (x1, y1), adds -(y1 - y0) * (i + 1 - (x0 + x1) / 2) to cell i (the trapezoid between the piece and
/// the cell's right side) and -(y1 - y0) to every cell right of it (the full width). The first term is
/// the paper's clipping of the shadow's sides to a boundary cell: each edge is cut at the grid lines
/// it crosses (its pieces are exactly its visible parts in the cells it passes through) and only
/// those cells are touched. The second term is the paper's inside test for every other cell: a
/// running sum along the row carries it across, so a cell that no boundary crosses gets exactly 0 or
/// 1 and a cell the shadow surrounds is fully dark. The identity is exact; the only error is the
/// rounding of the sums, ~1e-16 per piece.
///
/// Cost. The pieces are kept as a list (a few per boundary cell), bucketed by row and ordered by
/// column when the grid is written; the grid itself is written once, as runs of one value between
/// boundary cells, straight into the caller's array: O(boundary pieces + N) work plus one fill of the
/// M x N output, where a dense accumulation grid costs a clear, a prefix-sum pass and a copy.
/// The buffers only grow, so a steady sequence of steps does not allocate.
class CellCoverage {
 public:
  /// Starts a new region on a cells_u x cells_v grid covering [0, length_m] x [0, width_m].
  void reset(int cells_u, int cells_v, double length_m, double width_m);
  /// Adds one closed ring in panel coordinates [m]; its last vertex joins its first. Points outside
  /// the panel by rounding are clamped onto it (rings are expected inside the panel).
  void add_ring(std::span<const Vec2> ring);
  /// Writes the covered fraction of every cell, index j * M + i (M x N values), in [0, 1] up to
  /// rounding. Leaves the region in place (it can be written again).
  void write_covered(std::span<double> out);
  /// Writes the lit fraction of every cell, clamp(1 - covered, 0, 1), index j * M + i.
  void write_lit(std::span<double> out);
  /// Edge pieces walked since reset(): the boundary work, one per (edge, cell) it passes through.
  long long boundary_pieces() const { return pieces_; }

 private:
  struct Piece {
    int row;
    int col;
    double area;   // trapezoid term for cell (col, row)
    double cover;  // full-width term for every cell right of it
  };
  void add_edge(Vec2 a, Vec2 b);
  void add_piece(const Vec2& a, const Vec2& b);
  template <class Value>
  void write(std::span<double> out, Value value);

  int m_ = 0;
  int n_ = 0;
  double cells_per_m_u_ = 1.0;
  double cells_per_m_v_ = 1.0;
  std::vector<Piece> list_;     // in the order the edges were walked
  std::vector<Piece> by_row_;   // bucketed by row (counting sort), then each row by column
  std::vector<int> row_start_;  // N + 1 offsets into by_row_
  long long pieces_ = 0;
};

}  // namespace umbra
