/// @file
/// Stage 6 of the vision pipeline (docs/vision.md, thesis §5.2.2 "double count elimination"): keep
/// one of the two copies of every segment that stage 4 found from both of its ends.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <unordered_map>
#include <utility>
#include <vector>

#include "kpo/vision/skeleton_graph.hpp"

namespace kpo {

/// Stage 6: removes the second copy of every segment. Two segments are copies when they run
/// over the same skeleton pixels — at least half the pixels of the shorter path belong to the
/// other (the two traces may differ at a staircase corner) and their end pixels are the same or
/// adjacent — or, for segments with no pixel between their points (two adjacent junction
/// pixels), when they join the same two pixels.
/// The first copy in order is kept. Complexity O(segments + path pixels).
template <class = void>
[[nodiscard]] inline skeleton_graph remove_double_counts(skeleton_graph g) {
  auto key = [](const pixel_pos& p) {
    return (static_cast<std::int64_t>(p.y) << 32) ^ static_cast<std::int64_t>(p.x & 0x7fffffff);
  };
  // Copies join the same pixels, or — when two adjacent junction pixels compete for the last
  // step — pixels next to each other.
  auto near = [](const pixel_pos& a, const pixel_pos& b) {
    return std::abs(a.x - b.x) <= 1 && std::abs(a.y - b.y) <= 1;
  };
  auto same_ends = [&](const skeleton_segment& a, const skeleton_segment& b) {
    return (near(a.from_pixel, b.from_pixel) && near(a.to_pixel, b.to_pixel)) ||
           (near(a.from_pixel, b.to_pixel) && near(a.to_pixel, b.from_pixel));
  };
  std::unordered_map<std::int64_t, int> owner;  // path pixel → kept segment
  std::vector<skeleton_segment> kept;
  std::vector<std::pair<int, int>> votes;  // (kept segment, pixels of this path it owns)
  for (auto& s : g.segments) {
    bool duplicate = false;
    if (s.path.empty()) {
      for (const auto& k : kept)
        if (k.path.empty() && ((k.from_pixel == s.from_pixel && k.to_pixel == s.to_pixel) ||
                               (k.from_pixel == s.to_pixel && k.to_pixel == s.from_pixel))) {
          duplicate = true;
          break;
        }
    } else {
      // Votes per kept segment owning one of this path's pixels (few distinct owners).
      votes.clear();
      for (const auto& p : s.path) {
        const auto it = owner.find(key(p));
        if (it == owner.end()) continue;
        auto v = std::find_if(votes.begin(), votes.end(),
                              [&](const std::pair<int, int>& e) { return e.first == it->second; });
        if (v == votes.end())
          votes.push_back({it->second, 1});
        else
          ++v->second;
      }
      for (const auto& [k, n] : votes) {
        const auto& other = kept[static_cast<std::size_t>(k)];
        const std::size_t shorter = std::min(s.path.size(), other.path.size());
        if (shorter > 0 && 2 * static_cast<std::size_t>(n) >= shorter && same_ends(s, other)) {
          duplicate = true;
          break;
        }
      }
    }
    if (duplicate) continue;
    for (const auto& p : s.path) owner.emplace(key(p), static_cast<int>(kept.size()));
    kept.push_back(std::move(s));
  }
  g.segments = std::move(kept);
  return g;
}

}  // namespace kpo
