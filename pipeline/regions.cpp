#include "pipeline/regions.hpp"

#include <numeric>

namespace pastel {

namespace {

// Union-find with path halving and union by size; the partition does not depend on which root wins.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n), size_(n, 1), internal_(n, 0.0f) {
    std::iota(parent_.begin(), parent_.end(), 0u);
  }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  std::uint32_t join(std::uint32_t a, std::uint32_t b, float weight) {
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
    internal_[a] = weight;
    return a;
  }
  std::uint32_t size(std::uint32_t root) const { return size_[root]; }
  float internal(std::uint32_t root) const { return internal_[root]; }

 private:
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint32_t> size_;
  std::vector<float> internal_;
};

constexpr std::uint32_t kNoEdge = 0xffffffu;
constexpr int kOffsets[4][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}};

}  // namespace

std::vector<std::uint32_t> felzenszwalb_from_sorted_edges(const std::vector<std::uint32_t>& keys,
                                                          const std::vector<std::uint32_t>& edge_ids, int width,
                                                          int height, const SegmentOptions& options,
                                                          std::uint32_t* region_count) {
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  DisjointSets sets(pixels);
  const auto endpoints = [&](std::uint32_t edge) {
    const std::uint32_t p = edge / 4;
    const auto d = edge % 4;
    const int x = static_cast<int>(p % width) + kOffsets[d][0];
    const int y = static_cast<int>(p / width) + kOffsets[d][1];
    return std::make_pair(p, static_cast<std::uint32_t>(y * width + x));
  };
  const float inverse_scale = 1.0f / options.key_scale;
  std::size_t valid = 0;
  while (valid < keys.size() && keys[valid] != kNoEdge) ++valid;

  for (std::size_t e = 0; e < valid; ++e) {
    const auto [p, q] = endpoints(edge_ids[e]);
    const auto a = sets.find(p);
    const auto b = sets.find(q);
    if (a == b) continue;
    const float weight = static_cast<float>(keys[e]) * inverse_scale;
    const float threshold_a = sets.internal(a) + options.k / static_cast<float>(sets.size(a));
    const float threshold_b = sets.internal(b) + options.k / static_cast<float>(sets.size(b));
    if (weight < std::min(threshold_a, threshold_b)) sets.join(a, b, weight);
  }
  const auto min_size = static_cast<std::uint32_t>(std::max(0, options.min_size));
  for (std::size_t e = 0; e < valid; ++e) {
    const auto [p, q] = endpoints(edge_ids[e]);
    const auto a = sets.find(p);
    const auto b = sets.find(q);
    if (a != b && (sets.size(a) < min_size || sets.size(b) < min_size)) {
      sets.join(a, b, static_cast<float>(keys[e]) * inverse_scale);
    }
  }
  std::vector<std::uint32_t> compact(pixels, UINT32_MAX);
  std::vector<std::uint32_t> labels(pixels);
  std::uint32_t next = 0;
  for (std::size_t i = 0; i < pixels; ++i) {
    const auto root = sets.find(static_cast<std::uint32_t>(i));
    if (compact[root] == UINT32_MAX) compact[root] = next++;
    labels[i] = compact[root];
  }
  if (region_count) *region_count = next;
  return labels;
}

}  // namespace pastel
