#include "pipeline/regions.hpp"

#include <algorithm>
#include <utility>

namespace pastel {

namespace {

// Union-find with path halving and union by size; the partition does not depend on which root wins. A
// node keeps its root's merge threshold Int(C) + k / |C| beside its parent and size, so testing an edge touches
// one 12-byte record per endpoint and divides nothing.
class DisjointSets {
 public:
  DisjointSets(std::size_t n, float k) : nodes_(n), k_(k) {
    for (std::size_t i = 0; i < n; ++i) nodes_[i] = {static_cast<std::uint32_t>(i), 1, k};
  }
  std::uint32_t find(std::uint32_t x) {
    while (nodes_[x].parent != x) {
      nodes_[x].parent = nodes_[nodes_[x].parent].parent;
      x = nodes_[x].parent;
    }
    return x;
  }
  // Edges arrive in increasing weight, so the merged set's largest internal edge is `weight`.
  void join(std::uint32_t a, std::uint32_t b, float weight) {
    if (nodes_[a].size < nodes_[b].size) std::swap(a, b);
    nodes_[b].parent = a;
    nodes_[a].size += nodes_[b].size;
    nodes_[a].threshold = weight + k_ / static_cast<float>(nodes_[a].size);
  }
  // Points every node at its root, so that later finds are one step.
  void flatten() {
    for (std::uint32_t x = 0; x < nodes_.size(); ++x) nodes_[x].parent = find(x);
  }
  std::uint32_t size(std::uint32_t root) const { return nodes_[root].size; }
  void prefetch(std::uint32_t x) const { __builtin_prefetch(&nodes_[x]); }
  // Once x's own record has arrived: its parent's, where most finds end.
  void prefetch_parent(std::uint32_t x) const { __builtin_prefetch(&nodes_[nodes_[x].parent]); }
  float threshold(std::uint32_t root) const { return nodes_[root].threshold; }

 private:
  struct Node {
    std::uint32_t parent, size;
    float threshold;
  };
  std::vector<Node> nodes_;
  float k_;
};

constexpr std::uint32_t kNoEdge = 0xffffffu;
// Edges come in weight order, so their pixels are all over the image: asking for the records of the edge
// this many ahead, and for their parents' half as far ahead, hides most of the memory latency once the
// image outgrows the caches.
constexpr std::size_t kPrefetchAhead = 32;
constexpr std::size_t kPrefetchParentsAhead = kPrefetchAhead / 2;

}  // namespace

std::vector<std::uint32_t> felzenszwalb_from_sorted_edges(const std::vector<std::uint32_t>& keys,
                                                          const std::vector<std::uint32_t>& edge_ids, int width,
                                                          int height, const SegmentOptions& options,
                                                          std::uint32_t* region_count) {
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  DisjointSets sets(pixels, options.k);
  // Edge 4p + d joins pixel p to its neighbour right, down-right, down or down-left.
  const std::uint32_t step[4] = {1u, static_cast<std::uint32_t>(width) + 1u, static_cast<std::uint32_t>(width),
                                 static_cast<std::uint32_t>(width) - 1u};
  const auto endpoints = [&](std::uint32_t edge) {
    const std::uint32_t p = edge / 4;
    return std::make_pair(p, p + step[edge % 4]);
  };
  const float inverse_scale = 1.0f / options.key_scale;
  std::size_t valid = 0;
  while (valid < keys.size() && keys[valid] != kNoEdge) ++valid;

  for (std::size_t e = 0; e < valid; ++e) {
    if (e + kPrefetchAhead < valid) {
      const auto [p_ahead, q_ahead] = endpoints(edge_ids[e + kPrefetchAhead]);
      sets.prefetch(p_ahead);
      sets.prefetch(q_ahead);
    }
    if (e + kPrefetchParentsAhead < valid) {
      const auto [p_ahead, q_ahead] = endpoints(edge_ids[e + kPrefetchParentsAhead]);
      sets.prefetch_parent(p_ahead);
      sets.prefetch_parent(q_ahead);
    }
    const auto [p, q] = endpoints(edge_ids[e]);
    const auto a = sets.find(p);
    const auto b = sets.find(q);
    if (a == b) continue;
    const float weight = static_cast<float>(keys[e]) * inverse_scale;
    if (weight < std::min(sets.threshold(a), sets.threshold(b))) sets.join(a, b, weight);
  }
  const auto min_size = static_cast<std::uint32_t>(std::max(0, options.min_size));
  sets.flatten();
  // Sizes only grow, so an edge between two pixels whose regions are large now never joins in this pass:
  // one byte a pixel (it stays in cache) rules out most edges before any find.
  std::vector<std::uint8_t> small(pixels);
  for (std::uint32_t i = 0; i < pixels; ++i) small[i] = sets.size(sets.find(i)) < min_size;
  for (std::size_t e = 0; e < valid; ++e) {
    const auto [p, q] = endpoints(edge_ids[e]);
    if (!small[p] && !small[q]) continue;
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
