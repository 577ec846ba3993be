#include "internal/cell_coverage.hpp"

#include "umbra/model/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace umbra {

namespace {

// The cells step is bound by writing the M x N doubles (8 MB at 1000^2): runs of one value make up
// nearly all of it. On x86-64 the string store writes whole cache lines without reading them first;
// measured on the benchmark machine over 1000-cell rows: 0.29 ms for 10^6 cells against 0.32 ms
// for the SSE2 loop std::fill compiles to (the baseline target has no wider stores), the same as
// memset and as AVX-512 stores. Short runs stay a plain loop (the string store's start-up cost).
void fill_run(double* first, double* last, double value) {
#if defined(__x86_64__) && defined(__GNUC__)
  size_t n = static_cast<size_t>(last - first);
  if (n >= 64) {
    std::uint64_t bits;
    std::memcpy(&bits, &value, sizeof bits);
    asm volatile("rep stosq" : "+D"(first), "+c"(n) : "a"(bits) : "memory");
    return;
  }
#endif
  std::fill(first, last, value);
}

}  // namespace

void CellCoverage::reset(int cells_u, int cells_v, double length_m, double width_m) {
  UMBRA_CHECK(cells_u > 0 && cells_v > 0 && length_m > 0.0 && width_m > 0.0);
  m_ = cells_u;
  n_ = cells_v;
  cells_per_m_u_ = cells_u / length_m;
  cells_per_m_v_ = cells_v / width_m;
  list_.clear();
  // A convex shadow inside the panel crosses at most 2 (M + N) cells plus one per vertex; room for
  // twice that up front keeps steps whose shadow changes a little from growing the list one by one.
  list_.reserve(4 * (static_cast<size_t>(m_) + n_) + 256);
  pieces_ = 0;
}

void CellCoverage::add_ring(std::span<const Vec2> ring) {
  const size_t n = ring.size();
  if (n < 3) return;
  auto to_cells = [&](const Vec2& p) {
    return Vec2(std::clamp(p.x() * cells_per_m_u_, 0.0, static_cast<double>(m_)),
                std::clamp(p.y() * cells_per_m_v_, 0.0, static_cast<double>(n_)));
  };
  Vec2 prev = to_cells(ring[n - 1]);
  for (size_t i = 0; i < n; ++i) {
    const Vec2 cur = to_cells(ring[i]);
    add_edge(prev, cur);
    prev = cur;
  }
}

void CellCoverage::add_edge(Vec2 a, Vec2 b) {
  const double dx = b.x() - a.x();
  const double dy = b.y() - a.y();
  if (dy == 0.0) return;  // a horizontal edge has no -dy term: it contributes nothing
  constexpr double kNever = std::numeric_limits<double>::infinity();
  // Walk the cells the edge passes through by the parameters t in (0, 1) where it meets the
  // vertical (x = integer) and horizontal (y = integer) grid lines, in order. Each parameter is
  // computed from the edge's start, not accumulated, and the coordinate on the line crossed is set
  // exactly, so neighbouring pieces share their end points bit for bit.
  const double step_x = dx > 0.0 ? 1.0 : -1.0;
  const double step_y = dy > 0.0 ? 1.0 : -1.0;
  double gx = dx > 0.0 ? std::floor(a.x()) + 1.0 : std::ceil(a.x()) - 1.0;
  double gy = dy > 0.0 ? std::floor(a.y()) + 1.0 : std::ceil(a.y()) - 1.0;
  double tx = dx != 0.0 ? (gx - a.x()) / dx : kNever;
  double ty = (gy - a.y()) / dy;
  Vec2 cur = a;
  for (;;) {
    if (tx >= 1.0 && ty >= 1.0) {
      add_piece(cur, b);
      return;
    }
    Vec2 next;
    if (tx < ty) {
      next = {gx, a.y() + dy * tx};
      gx += step_x;
      tx = (gx - a.x()) / dx;
    } else if (ty < tx) {
      next = {a.x() + dx * ty, gy};
      gy += step_y;
      ty = (gy - a.y()) / dy;
    } else {  // through a grid corner
      next = {gx, gy};
      gx += step_x;
      gy += step_y;
      tx = (gx - a.x()) / dx;
      ty = (gy - a.y()) / dy;
    }
    add_piece(cur, next);
    cur = next;
  }
}

void CellCoverage::add_piece(const Vec2& a, const Vec2& b) {
  ++pieces_;
  const double dy = b.y() - a.y();
  if (dy == 0.0) return;
  const double xm = 0.5 * (a.x() + b.x());
  const double ym = 0.5 * (a.y() + b.y());
  // The piece lies in one cell; its midpoint names it (clamped: a piece on the panel's right or top
  // side belongs to the last column or row, where its terms are zero or fall off the grid).
  const int i = std::clamp(static_cast<int>(std::floor(xm)), 0, m_ - 1);
  const int j = std::clamp(static_cast<int>(std::floor(ym)), 0, n_ - 1);
  list_.push_back({j, i, -dy * (i + 1.0 - xm), -dy});
}

template <class Value>
void CellCoverage::write(std::span<double> out, Value value) {
  UMBRA_CHECK(out.size() == static_cast<size_t>(m_) * n_);
  // Counting sort by row (stable, so each cell sums its pieces in the order they were walked).
  row_start_.assign(static_cast<size_t>(n_) + 1, 0);
  for (const Piece& p : list_) ++row_start_[p.row + 1];
  for (int j = 0; j < n_; ++j) row_start_[j + 1] += row_start_[j];
  by_row_.resize(list_.size());
  for (const Piece& p : list_) by_row_[row_start_[p.row]++] = p;
  // row_start_[j] now holds the end of row j, i.e. the start of row j + 1.
  int begin = 0;
  const auto by_col = [](const Piece& x, const Piece& y) { return x.col < y.col; };
  for (int j = 0; j < n_; ++j) {
    const int end = row_start_[j];
    double* row = out.data() + static_cast<size_t>(j) * m_;
    Piece* first = by_row_.data() + begin;
    Piece* last = by_row_.data() + end;
    // A row holds a few pieces per boundary crossing: insertion sort keeps them stable and is the
    // fastest there; a long horizontal run of boundary (hundreds of pieces) takes the library sort.
    if (last - first <= 32) {
      for (Piece* p = first + 1; p < last; ++p) {
        const Piece x = *p;
        Piece* q = p;
        for (; q > first && (q - 1)->col > x.col; --q) *q = *(q - 1);
        *q = x;
      }
    } else {
      std::sort(first, last, by_col);
    }
    // One pass along the row: runs between boundary cells take the winding number to their left.
    double full = 0.0;
    int filled = 0;
    for (Piece* p = first; p < last;) {
      const int i = p->col;
      if (i > filled) fill_run(row + filled, row + i, value(full));
      double area = 0.0, cover = 0.0;
      for (; p < last && p->col == i; ++p) {
        area += p->area;
        cover += p->cover;
      }
      row[i] = value(area + full);
      full += cover;
      filled = i + 1;
    }
    if (filled < m_) fill_run(row + filled, row + m_, value(full));
    begin = end;
  }
}

void CellCoverage::write_covered(std::span<double> out) {
  write(out, [](double covered) { return covered; });
}

void CellCoverage::write_lit(std::span<double> out) {
  write(out, [](double covered) { return std::clamp(1.0 - covered, 0.0, 1.0); });
}

}  // namespace umbra
