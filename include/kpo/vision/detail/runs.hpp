/// @file
/// Run-length connected-component labelling of binary masks (internal to the vision layer).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

#include "kpo/vision/detail/scan.hpp"
#include "kpo/vision/image.hpp"

namespace kpo::detail {

/// A horizontal run of equal pixels: row y, columns x0..x1 inclusive.
struct pixel_run {
  int y = 0;
  int x0 = 0;
  int x1 = 0;
};

/// One connected component of runs.
struct run_component {
  std::int64_t area = 0;  ///< pixels
  int x = 0;              ///< first pixel in raster order
  int y = 0;
  int min_x = 0, min_y = 0, max_x = 0, max_y = 0;  ///< bounding box (inclusive)
  bool touches_border = false;                     ///< some pixel lies on the image border
};

/// Runs of pixels that are foreground (`foreground` = true: value ≠ 0) or background, in
/// raster order. Complexity O(W·H).
template <class = void>
inline void find_runs(const view_u8& m, bool foreground, std::vector<pixel_run>& runs) {
  runs.clear();
  const int w = m.width();
  for (int y = 0; y < m.height(); ++y) {
    const std::uint8_t* r = m.row(y);
    int x = 0;
    while (x < w) {
      const int x0 = find_in_row(r, x, w, !foreground);  // first pixel of a run
      if (x0 >= w) break;
      x = find_in_row(r, x0, w, foreground);  // one past its last pixel
      runs.push_back({y, x0, x - 1});
    }
  }
}

/// Labels runs (raster order, as `find_runs` gives them) into connected components:
/// 8-connectivity when `eight`, else 4-connectivity. `label[i]` receives the component of run i;
/// components are numbered in raster order of their first pixel. Complexity O(runs · α).
template <class = void>
inline std::vector<run_component> label_runs(const std::vector<pixel_run>& runs, bool eight,
                                             int width, int height, std::vector<int>& label) {
  const std::size_t n = runs.size();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int a) {
    while (parent[static_cast<std::size_t>(a)] != a) {
      const auto ua = static_cast<std::size_t>(a);
      parent[ua] = parent[static_cast<std::size_t>(parent[ua])];
      a = parent[ua];
    }
    return a;
  };
  auto unite = [&](int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b)
      parent[static_cast<std::size_t>(b)] = a;
    else
      parent[static_cast<std::size_t>(a)] = b;
  };
  const int slack = eight ? 1 : 0;
  std::size_t prev_begin = 0, prev_end = 0;  // runs of the previous row
  std::size_t i = 0;
  while (i < n) {
    const int y = runs[i].y;
    std::size_t row_end = i;
    while (row_end < n && runs[row_end].y == y) ++row_end;
    const bool adjacent_row = prev_end > prev_begin && runs[prev_begin].y == y - 1;
    if (adjacent_row) {
      std::size_t j = prev_begin;
      for (std::size_t k = i; k < row_end; ++k) {
        const pixel_run& a = runs[k];
        while (j < prev_end && runs[j].x1 + slack < a.x0) ++j;
        for (std::size_t t = j; t < prev_end && runs[t].x0 <= a.x1 + slack; ++t)
          unite(static_cast<int>(k), static_cast<int>(t));
      }
    }
    prev_begin = i;
    prev_end = row_end;
    i = row_end;
  }
  label.assign(n, -1);
  std::vector<int> root_label(n, -1);
  std::vector<run_component> comps;
  for (std::size_t k = 0; k < n; ++k) {
    const auto root = static_cast<std::size_t>(find(static_cast<int>(k)));
    if (root_label[root] < 0) {
      root_label[root] = static_cast<int>(comps.size());
      run_component c;
      c.x = runs[k].x0;
      c.y = runs[k].y;
      c.min_x = runs[k].x0;
      c.max_x = runs[k].x1;
      c.min_y = c.max_y = runs[k].y;
      comps.push_back(c);
    }
    const int l = root_label[root];
    label[k] = l;
    run_component& c = comps[static_cast<std::size_t>(l)];
    const pixel_run& r = runs[k];
    c.area += r.x1 - r.x0 + 1;
    c.min_x = std::min(c.min_x, r.x0);
    c.max_x = std::max(c.max_x, r.x1);
    c.min_y = std::min(c.min_y, r.y);
    c.max_y = std::max(c.max_y, r.y);
    if (r.y == 0 || r.y == height - 1 || r.x0 == 0 || r.x1 == width - 1) c.touches_border = true;
  }
  return comps;
}

}  // namespace kpo::detail
