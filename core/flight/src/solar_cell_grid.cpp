#include "umbra/flight/solar_cell_grid.hpp"

#include "umbra/model/error.hpp"
#include "umbra/model/limits.hpp"

#include <algorithm>
#include <ostream>
#include <stdexcept>
#include <string>

namespace umbra {

namespace {

// Along one axis: `shadow` cells over `solar` cells of the same extent, in units of extent /
// (shadow x solar), so shadow cell i is [i solar, (i + 1) solar) and solar cell k is
// [k shadow, (k + 1) shadow), `shadow` units long. Each solar cell's overlapping shadow cells with
// the overlap in whole units (exact as doubles up to 2^53).
template <class Overlap>
std::vector<std::vector<Overlap>> axis_cover(int shadow, int solar) {
  std::vector<std::vector<Overlap>> cover(static_cast<size_t>(solar));
  const long long s = shadow, c = solar;
  for (long long k = 0; k < c; ++k) {
    const long long lo = k * s, hi = (k + 1) * s;
    for (long long i = lo / c; i * c < hi; ++i) {
      const long long overlap = std::min(hi, (i + 1) * c) - std::max(lo, i * c);
      if (overlap > 0) cover[static_cast<size_t>(k)].push_back({static_cast<int>(i), static_cast<double>(overlap)});
    }
  }
  return cover;
}

// The weighted mean over one solar cell's terms: sum(units x value) / length, divided once at the
// end so that the units sum to the length exactly (a fully lit solar cell is 1, not 1 - 1e-16). A
// solar cell inside one shadow cell takes that cell's value as it is, to the bit.
template <class Overlap, class Value>
double weighted_mean(const std::vector<Overlap>& terms, double length, const Value& value) {
  if (terms.size() == 1) return value(terms[0].cell);
  double sum = 0;
  for (const Overlap& t : terms) sum += t.units * value(t.cell);
  return sum / length;
}

// Along the rows: out[r n_out + k] = the mean over cover[k] of in(r, i), for rows r < rows.
template <class Overlap, class In>
void reduce_along_rows(const std::vector<std::vector<Overlap>>& cover, double length, const In& in, int rows,
                       std::vector<double>& out) {
  const size_t n_out = cover.size();
  out.resize(static_cast<size_t>(rows) * n_out);
  for (int r = 0; r < rows; ++r) {
    for (size_t k = 0; k < n_out; ++k) {
      out[static_cast<size_t>(r) * n_out + k] = weighted_mean(cover[k], length, [&](int i) { return in(r, i); });
    }
  }
}

// Across the rows: out[l cols + c] = the mean over cover[l] of in(j, c), for columns c < cols.
template <class Overlap, class In>
void reduce_across_rows(const std::vector<std::vector<Overlap>>& cover, double length, const In& in, int cols,
                        std::vector<double>& out) {
  const size_t n = static_cast<size_t>(cols);
  out.resize(cover.size() * n);
  for (size_t l = 0; l < cover.size(); ++l) {
    for (size_t c = 0; c < n; ++c) {
      out[l * n + c] = weighted_mean(cover[l], length, [&](int j) { return in(j, static_cast<int>(c)); });
    }
  }
}

}  // namespace

SolarCellGrid::SolarCellGrid(int shadow_u, int shadow_v, int solar_u, int solar_v)
    : shadow_u_(shadow_u), shadow_v_(shadow_v) {
  if (shadow_u < 1 || shadow_v < 1) throw std::invalid_argument("the shadow grid needs at least one cell each way");
  if (solar_u < 1 || solar_v < 1) throw std::invalid_argument("solar_cells must be at least 1 x 1");
  if (static_cast<long long>(solar_u) * solar_v > Limits::kMaxSolarCellsPerPanel) {
    throw std::invalid_argument(std::to_string(solar_u) + " x " + std::to_string(solar_v) +
                                " solar cells exceed the limit of " + std::to_string(Limits::kMaxSolarCellsPerPanel) +
                                " per panel");
  }
  along_u_ = axis_cover<Overlap>(shadow_u, solar_u);
  along_v_ = axis_cover<Overlap>(shadow_v, solar_v);
}

void SolarCellGrid::lit_fractions(const std::vector<double>& shadow, std::vector<double>& solar) const {
  const int m = shadow_u_, n = shadow_v_, nu = solar_u(), nv = solar_v();
  UMBRA_CHECK(shadow.size() == static_cast<size_t>(m) * static_cast<size_t>(n));
  auto lit = [&](int j, int i) {
    return std::clamp(shadow[static_cast<size_t>(j) * static_cast<size_t>(m) + static_cast<size_t>(i)], 0.0, 1.0);
  };
  // The intermediate grid is N x Nu (along u first) or Nv x M (along v first): the smaller one,
  // at most sqrt(M N Nu Nv) <= 2^22 values within the limits, and either order costs
  // M N + Nu Nv plus twice that intermediate.
  std::vector<double> half;
  if (static_cast<long long>(n) * nu <= static_cast<long long>(nv) * m) {
    reduce_along_rows(along_u_, m, lit, n, half);
    const size_t w = static_cast<size_t>(nu);
    reduce_across_rows(
        along_v_, n, [&](int j, int k) { return half[static_cast<size_t>(j) * w + static_cast<size_t>(k)]; }, nu,
        solar);
  } else {
    reduce_across_rows(along_v_, n, lit, m, half);
    const size_t w = static_cast<size_t>(m);
    reduce_along_rows(
        along_u_, m, [&](int l, int i) { return half[static_cast<size_t>(l) * w + static_cast<size_t>(i)]; }, nv,
        solar);
  }
}

std::ostream& operator<<(std::ostream& os, const SolarCellGrid& g) {
  return os << "SolarCellGrid{" << g.solar_u() << " x " << g.solar_v() << " solar cells under " << g.shadow_u() << " x "
            << g.shadow_v() << " shadow cells}";
}

}  // namespace umbra
