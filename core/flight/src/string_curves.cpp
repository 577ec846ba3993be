// The strings' curves (identical strings grouped, each curve's levels, bypass groups and samples)
// and the panel layouts that make the strings.
#include "internal/string_curves.hpp"

#include <map>
#include <stdexcept>
#include <string>

namespace umbra {

namespace power_internal {

namespace {

// Uniform part of each string's current grid; the knees get extra points (kKneeOffsets).
constexpr int kCurrentGrid = 48;
// Relative offsets below each photocurrent level where a cell's V(I) bends from its maximum-power
// voltage to zero (Isc - Imp is 3 % of Isc for the 3G30C): points clustered there keep the sampled
// curve within ~1e-4 of the exact one where it matters.
constexpr double kKneeOffsets[] = {0.3,   0.2,   0.15,  0.12,  0.1,    0.08,   0.07,   0.06,  0.05,
                                   0.045, 0.04,  0.035, 0.03,  0.026,  0.022,  0.019,  0.016, 0.013,
                                   0.01,  0.008, 0.006, 0.004, 0.0025, 0.0012, 0.0005, 0.0};

Curve build_curve(const std::vector<int>& cells, const std::vector<double>& level_of_cell, int cells_per_group) {
  Curve c;
  const size_t n = cells.size();
  const size_t chunk = cells_per_group > 0 ? static_cast<size_t>(cells_per_group) : n;
  std::vector<std::pair<int, int>> counts;
  for (size_t start = 0; start < n; start += chunk) {
    counts.clear();
    const size_t end = std::min(n, start + chunk);
    for (size_t q = start; q < end; ++q) {
      const double level = level_of_cell[static_cast<size_t>(cells[q])];
      size_t k = 0;
      while (k < c.levels.size() && c.levels[k] != level) ++k;
      if (k == c.levels.size()) c.levels.push_back(level);
      auto hit =
          std::find_if(counts.begin(), counts.end(), [&](const auto& p) { return p.first == static_cast<int>(k); });
      if (hit == counts.end())
        counts.emplace_back(static_cast<int>(k), 1);
      else
        ++hit->second;
    }
    std::sort(counts.begin(), counts.end());
    auto g = std::find_if(c.groups.begin(), c.groups.end(), [&](const Curve::Group& x) { return x.counts == counts; });
    if (g == c.groups.end()) {
      c.groups.push_back({counts, static_cast<int>(end - start), 1});
    } else {
      ++g->multiplicity;
    }
  }
  for (double l : c.levels) c.max_level = std::max(c.max_level, l);
  return c;
}

}  // namespace

std::vector<Curve> group_strings(const PanelElectrical& el, CellFractions frac, std::vector<int>& type_of) {
  const size_t ns = el.strings.size();
  type_of.assign(ns, -1);
  std::vector<Curve> curves;
  struct UniformKey {
    size_t n;
    double f;
    int type;
  };
  std::vector<UniformKey> uniform_keys;
  std::map<std::vector<double>, int> mixed_keys;
  std::vector<std::vector<double>> groups;
  std::vector<double> key;
  const int chunk = el.cells_per_diode;
  for (size_t s = 0; s < ns; ++s) {
    const auto& cells = el.strings[s];
    const double f0 = frac(cells[0]);
    bool uniform_string = true;
    for (int c : cells) {
      if (frac(c) != f0) {
        uniform_string = false;
        break;
      }
    }
    int type = -1;
    if (uniform_string) {
      for (const UniformKey& k : uniform_keys) {
        if (k.n == cells.size() && k.f == f0) type = k.type;
      }
      if (type < 0) {
        type = static_cast<int>(curves.size());
        uniform_keys.push_back({cells.size(), f0, type});
        curves.emplace_back().representative = static_cast<int>(s);
      }
    } else {
      const size_t g = chunk > 0 ? static_cast<size_t>(chunk) : cells.size();
      groups.clear();
      for (size_t start = 0; start < cells.size(); start += g) {
        std::vector<double> grp;
        for (size_t q = start; q < std::min(cells.size(), start + g); ++q) grp.push_back(frac(cells[q]));
        std::sort(grp.begin(), grp.end());
        grp.insert(grp.begin(), static_cast<double>(grp.size()));
        groups.push_back(std::move(grp));
      }
      std::sort(groups.begin(), groups.end());
      key.clear();
      for (const auto& grp : groups) key.insert(key.end(), grp.begin(), grp.end());
      auto [it, inserted] = mixed_keys.try_emplace(key, static_cast<int>(curves.size()));
      if (inserted) curves.emplace_back().representative = static_cast<int>(s);
      type = it->second;
    }
    type_of[s] = type;
    ++curves[static_cast<size_t>(type)].strings;
  }
  return curves;
}

void build_curves(std::vector<Curve>& curves, const PanelElectrical& el, CellFractions frac, double iph_full,
                  int cell_count) {
  // Photocurrent of every cell that a representative string uses.
  std::vector<double> level(static_cast<size_t>(cell_count), 0.0);
  for (Curve& c : curves) {
    const auto& cells = el.strings[static_cast<size_t>(c.representative)];
    for (int q : cells) level[static_cast<size_t>(q)] = iph_full * frac(q);
    const int strings = c.strings, rep = c.representative;
    c = build_curve(cells, level, el.cells_per_diode);
    c.strings = strings;
    c.representative = rep;
  }
}

void sample_curve(Curve& c, const Context& ctx, double v_max, double iph_full, bool blocking) {
  double i_lo = 0;
  if (!blocking) {
    double step = 1e-3 * std::max(iph_full, 1e-12);
    for (int k = 0; k < 300 && ctx.voltage(c, i_lo, nullptr) < v_max; ++k) i_lo -= (step *= 2);
  }
  const double i_hi = c.max_level;
  std::vector<double>& is = c.i_samples;
  is.clear();
  for (int k = 0; k <= kCurrentGrid; ++k) is.push_back(i_lo + (i_hi - i_lo) * k / kCurrentGrid);
  for (double l : c.levels) {
    if (!(l > 0)) continue;
    for (double off : kKneeOffsets) {
      const double i = l * (1.0 - off);
      if (i > i_lo && i < i_hi) is.push_back(i);
    }
  }
  std::sort(is.begin(), is.end());
  is.erase(std::unique(is.begin(), is.end()), is.end());
  c.v_samples.resize(is.size());
  for (size_t k = 0; k < is.size(); ++k) c.v_samples[k] = ctx.voltage(c, is[k], nullptr);
}

}  // namespace power_internal

// Layouts

std::vector<std::vector<int>> make_strings(const std::string& layout, int n, int mu, int nv, int bu, int bv) {
  if (mu <= 0 || nv <= 0) throw std::invalid_argument("panel has no cells");
  std::vector<std::vector<int>> strings;
  if (layout == "blocks") {
    if (bu <= 0 || bv <= 0) throw std::invalid_argument("blocks need a block size [bu, bv]");
    if (mu % bu != 0 || nv % bv != 0) {
      throw std::invalid_argument("block " + std::to_string(bu) + " x " + std::to_string(bv) + " must divide the " +
                                  std::to_string(mu) + " x " + std::to_string(nv) + " cells");
    }
    for (int j0 = 0; j0 < nv; j0 += bv) {
      for (int i0 = 0; i0 < mu; i0 += bu) {
        std::vector<int> s;
        for (int j = 0; j < bv; ++j) {
          for (int k = 0; k < bu; ++k) s.push_back((j0 + j) * mu + i0 + (j % 2 == 0 ? k : bu - 1 - k));
        }
        strings.push_back(std::move(s));
      }
    }
    return strings;
  }
  std::vector<int> order;
  order.reserve(static_cast<size_t>(mu) * static_cast<size_t>(nv));
  if (layout == "rows") {
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i < mu; ++i) order.push_back(j * mu + i);
  } else if (layout == "columns") {
    for (int i = 0; i < mu; ++i)
      for (int j = 0; j < nv; ++j) order.push_back(j * mu + i);
  } else if (layout == "serpentine") {
    for (int j = 0; j < nv; ++j)
      for (int k = 0; k < mu; ++k) order.push_back(j * mu + (j % 2 == 0 ? k : mu - 1 - k));
  } else {
    throw std::invalid_argument("unknown layout '" + layout + "'");
  }
  if (n <= 0 || order.size() % static_cast<size_t>(n) != 0) {
    throw std::invalid_argument("cells_per_string " + std::to_string(n) + " must divide the panel's " +
                                std::to_string(order.size()) + " cells");
  }
  for (size_t s = 0; s < order.size(); s += static_cast<size_t>(n)) {
    strings.emplace_back(order.begin() + static_cast<long>(s), order.begin() + static_cast<long>(s) + n);
  }
  return strings;
}

}  // namespace umbra
