#include "pipeline/region_merge.hpp"

#include <algorithm>
#include <numeric>
#include <queue>
#include <set>
#include <tuple>

namespace pastel {

namespace {

double merge_cost(const RegionDescriptor& a, const RegionDescriptor& b, double reference_pixels) {
  double distance = 0.0;
  for (std::size_t k = 0; k < a.mean.size(); ++k) distance += (a.mean[k] - b.mean[k]) * (a.mean[k] - b.mean[k]);
  return distance * std::min(1.0, std::min(a.pixels, b.pixels) / reference_pixels);
}

struct Candidate {
  double cost;
  std::uint32_t a, b;              // a < b
  std::uint32_t stamp_a, stamp_b;  // the regions' versions when the cost was taken
  bool operator>(const Candidate& other) const { return std::tie(cost, a, b) > std::tie(other.cost, other.a, other.b); }
};

}  // namespace

std::vector<std::uint32_t> merge_regions(const std::vector<std::uint32_t>& labels, ImageSize size,
                                         std::vector<RegionDescriptor> regions, std::uint32_t target,
                                         std::uint32_t* merged_count) {
  const auto count = static_cast<std::uint32_t>(regions.size());
  std::vector<std::set<std::uint32_t>> neighbours(count);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * size.width + x;
      const auto here = labels[i];
      if (x + 1 < size.width && labels[i + 1] != here) {
        neighbours[here].insert(labels[i + 1]);
        neighbours[labels[i + 1]].insert(here);
      }
      if (y + 1 < size.height && labels[i + size.width] != here) {
        neighbours[here].insert(labels[i + size.width]);
        neighbours[labels[i + size.width]].insert(here);
      }
    }
  }
  const double reference = std::max(1.0, kSmallRegionShare * static_cast<double>(size.pixels()));
  std::vector<std::uint32_t> parent(count), stamp(count, 0);
  std::iota(parent.begin(), parent.end(), 0u);
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> queue;
  for (std::uint32_t a = 0; a < count; ++a) {
    for (const auto b : neighbours[a]) {
      if (a < b) queue.push({merge_cost(regions[a], regions[b], reference), a, b, 0, 0});
    }
  }
  std::uint32_t alive = 0;
  for (const auto& region : regions) alive += region.pixels > 0.0 ? 1 : 0;
  while (alive > target && !queue.empty()) {
    const Candidate next = queue.top();
    queue.pop();
    if (parent[next.a] != next.a || parent[next.b] != next.b || stamp[next.a] != next.stamp_a ||
        stamp[next.b] != next.stamp_b) {
      continue;  // one side has merged or changed since this cost was taken
    }
    // b joins a: a's mean and size become the pair's, its neighbours the union of both.
    auto& a = regions[next.a];
    const auto& b = regions[next.b];
    const double total = a.pixels + b.pixels;
    for (std::size_t k = 0; k < a.mean.size(); ++k) {
      a.mean[k] = (a.mean[k] * a.pixels + b.mean[k] * b.pixels) / std::max(1.0, total);
    }
    a.pixels = total;
    parent[next.b] = next.a;
    stamp[next.a]++;
    --alive;
    for (const auto n : neighbours[next.b]) {
      if (n == next.a) continue;
      neighbours[n].erase(next.b);
      neighbours[n].insert(next.a);
      neighbours[next.a].insert(n);
    }
    neighbours[next.a].erase(next.b);
    neighbours[next.b].clear();
    for (const auto n : neighbours[next.a]) {
      const auto low = std::min(next.a, n), high = std::max(next.a, n);
      queue.push({merge_cost(regions[low], regions[high], reference), low, high, stamp[low], stamp[high]});
    }
  }
  const auto root = [&](std::uint32_t r) {
    while (parent[r] != r) r = parent[r];
    return r;
  };
  // Compact ids in raster order of each merged region's first pixel.
  constexpr std::uint32_t kUnset = ~0u;
  std::vector<std::uint32_t> id_of_root(count, kUnset);
  std::uint32_t next_id = 0;
  for (const auto label : labels) {
    const auto r = root(label);
    if (id_of_root[r] == kUnset) id_of_root[r] = next_id++;
  }
  std::vector<std::uint32_t> merged(count);
  for (std::uint32_t r = 0; r < count; ++r) {
    const auto id = id_of_root[root(r)];
    merged[r] = id == kUnset ? 0 : id;  // no pixel of the map is in region r
  }
  *merged_count = next_id;
  return merged;
}

}  // namespace pastel
