#include "pipeline/dart_set.hpp"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <future>
#include <map>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <tuple>

#include "pipeline/rng.hpp"
#include "pipeline/stroke_table.hpp"

namespace pastel {

namespace {

// Points of a torus in a uniform grid of buckets, for neighbour queries within `radius`.
class TorusGrid {
 public:
  TorusGrid(const std::vector<Point>& points, const std::vector<int>& alive, float tile, float radius)
      : points_(points), tile_(tile) {
    side_ = std::max(1, static_cast<int>(tile / radius));
    bucket_ = tile / static_cast<float>(side_);
    // Buckets as one array ordered by bucket (a counting sort), first_[b] .. first_[b + 1].
    first_.assign(static_cast<std::size_t>(side_) * side_ + 1, 0);
    for (int i : alive) first_[index(points[i]) + 1]++;
    for (std::size_t b = 1; b < first_.size(); ++b) first_[b] += first_[b - 1];
    members_.resize(alive.size());
    std::vector<std::size_t> next(first_.begin(), first_.end() - 1);
    for (int i : alive) members_[next[index(points[i])]++] = i;
  }

  template <class F>
  void for_neighbours(int i, float radius, F&& visit) const {
    const Point& p = points_[i];
    const int reach = static_cast<int>(std::ceil(radius / bucket_));
    const int bx = cell(p[0]);
    const int by = cell(p[1]);
    const int span = std::min(2 * reach + 1, side_);
    for (int dy = 0; dy < span; ++dy) {
      for (int dx = 0; dx < span; ++dx) {
        const int cx = ((bx - reach + dx) % side_ + side_) % side_;
        const int cy = ((by - reach + dy) % side_ + side_) % side_;
        const std::size_t b = static_cast<std::size_t>(cy) * side_ + cx;
        for (std::size_t m = first_[b]; m < first_[b + 1]; ++m) {
          const int j = members_[m];
          if (j == i) continue;
          const float d2 = squared_distance(p, points_[j]);
          if (d2 < radius * radius) visit(j, std::sqrt(d2));
        }
      }
    }
  }

  float squared_distance(const Point& a, const Point& b) const {
    float dx = std::fabs(a[0] - b[0]);
    float dy = std::fabs(a[1] - b[1]);
    dx = std::min(dx, tile_ - dx);
    dy = std::min(dy, tile_ - dy);
    return dx * dx + dy * dy;
  }

 private:
  int cell(float v) const { return std::min(side_ - 1, static_cast<int>(v / bucket_)); }
  std::size_t index(const Point& p) const { return static_cast<std::size_t>(cell(p[1])) * side_ + cell(p[0]); }

  const std::vector<Point>& points_;
  float tile_;
  int side_ = 1;
  float bucket_ = 1.0f;
  std::vector<std::size_t> first_;
  std::vector<int> members_;
};

// A binary max-heap of point indices by weight (ties: the larger index first, for determinism) that
// supports lowering a member's weight in place: elimination only ever lowers weights.
class WeightHeap {
 public:
  WeightHeap(const std::vector<int>& members, const std::vector<double>& weight) : weight_(weight), heap_(members) {
    slot_.assign(weight.size(), -1);
    for (std::size_t k = 0; k < heap_.size(); ++k) slot_[heap_[k]] = static_cast<int>(k);
    for (std::size_t k = heap_.size() / 2; k-- > 0;) sift_down(k);
  }
  bool empty() const { return heap_.empty(); }
  int pop() {
    const int top = heap_.front();
    move(heap_.size() - 1, 0);
    heap_.pop_back();
    slot_[top] = -1;
    if (!heap_.empty()) sift_down(0);
    return top;
  }
  // Call after weight[i] went down.
  void lowered(int i) {
    if (slot_[i] >= 0) sift_down(static_cast<std::size_t>(slot_[i]));
  }

 private:
  bool above(int a, int b) const { return weight_[a] > weight_[b] || (weight_[a] == weight_[b] && a > b); }
  void move(std::size_t from, std::size_t to) {
    heap_[to] = heap_[from];
    slot_[heap_[to]] = static_cast<int>(to);
  }
  void sift_down(std::size_t k) {
    const int item = heap_[k];
    for (;;) {
      std::size_t child = 2 * k + 1;
      if (child >= heap_.size()) break;
      if (child + 1 < heap_.size() && above(heap_[child + 1], heap_[child])) ++child;
      if (!above(heap_[child], item)) break;
      move(child, k);
      k = child;
    }
    heap_[k] = item;
    slot_[item] = static_cast<int>(k);
  }

  const std::vector<double>& weight_;
  std::vector<int> heap_;
  std::vector<int> slot_;
};

// Removes points from `alive` until `target` remain, the most crowded first (Yuksel's weights
// w = (1 - d / 2r_max)^8 with d clamped below at 2r_min); returns the removed points in removal order.
std::vector<int> eliminate(const std::vector<Point>& points, std::vector<int>& alive, std::size_t target, float tile) {
  const float area = tile * tile;
  const float r_max = std::sqrt(area / (2.0f * std::sqrt(3.0f) * static_cast<float>(target)));
  const float ratio = static_cast<float>(target) / static_cast<float>(alive.size());
  const float r_min = r_max * (1.0f - std::pow(ratio, 1.5f)) * 0.65f;
  const float radius = 2.0f * r_max;
  TorusGrid grid(points, alive, tile, radius);
  const auto weight_of = [&](float d) {
    const float x = 1.0f - std::max(d, 2.0f * r_min) / radius;
    const float x2 = x * x;
    const float x4 = x2 * x2;
    return x4 * x4;
  };

  std::vector<double> weight(points.size(), 0.0);
  std::vector<char> removed(points.size(), 1);
  for (int i : alive) removed[i] = 0;
  for (int i : alive) {
    grid.for_neighbours(i, radius, [&](int j, float d) {
      if (!removed[j]) weight[i] += weight_of(d);
    });
  }
  WeightHeap heap(alive, weight);
  std::vector<int> order;
  std::size_t remaining = alive.size();
  while (remaining > target && !heap.empty()) {
    const int i = heap.pop();
    removed[i] = 1;
    --remaining;
    order.push_back(i);
    grid.for_neighbours(i, radius, [&](int j, float d) {
      if (removed[j]) return;
      weight[j] -= weight_of(d);
      heap.lowered(j);
    });
  }
  alive.erase(std::remove_if(alive.begin(), alive.end(), [&](int i) { return removed[i] != 0; }), alive.end());
  return order;
}

}  // namespace

std::vector<Point> progressive_poisson_sequence(int count, float tile, std::uint32_t seed) {
  if (count <= 0) return {};
  const std::size_t n = static_cast<std::size_t>(count);
  std::vector<Point> candidates(5 * n);
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const auto c = static_cast<std::uint32_t>(i);
    candidates[i] = {tile * rng::pastel_uniform(seed, PASTEL_STREAM_DART_CANDIDATE, 2 * c),
                     tile * rng::pastel_uniform(seed, PASTEL_STREAM_DART_CANDIDATE, 2 * c + 1)};
  }
  // Neighbours close in memory too: order the candidates along rows of 4-pixel bands first.
  std::stable_sort(candidates.begin(), candidates.end(), [](const Point& a, const Point& b) {
    const int ba = static_cast<int>(a[1] / 4.0f), bb = static_cast<int>(b[1] / 4.0f);
    return ba != bb ? ba < bb : a[0] < b[0];
  });
  std::vector<int> alive(candidates.size());
  std::iota(alive.begin(), alive.end(), 0);
  eliminate(candidates, alive, n, tile);

  // Halving stages: the points removed while going from m to m/2 take ranks m-1 down to m/2.
  std::vector<Point> sequence(n);
  std::size_t m = alive.size();
  while (m > 1) {
    const std::size_t half = m / 2;
    const auto removed = eliminate(candidates, alive, half, tile);
    std::size_t rank = m;
    for (int i : removed) sequence[--rank] = candidates[i];
    m = half;
  }
  sequence[0] = candidates[alive.front()];
  return sequence;
}

std::vector<Point> cached_poisson_sequence(int count, int tile, std::uint32_t seed, const BinaryCache& disk) {
  // Change the version whenever progressive_poisson_sequence changes what it returns.
  const std::string key = "progressive Poisson sequence v1\n" + std::to_string(count) + " " + std::to_string(tile) +
                          " " + std::to_string(seed);
  const std::size_t bytes = static_cast<std::size_t>(count) * sizeof(Point);
  if (const auto stored = disk.load(key); stored && stored->size() == bytes) {
    std::vector<Point> sequence(static_cast<std::size_t>(count));
    std::memcpy(sequence.data(), stored->data(), bytes);
    return sequence;
  }
  auto sequence = progressive_poisson_sequence(count, static_cast<float>(tile), seed);
  std::vector<unsigned char> raw(bytes);
  std::memcpy(raw.data(), sequence.data(), bytes);
  disk.store(key, raw);
  return sequence;
}

namespace {
int longest_count(int tile) {
  return static_cast<int>(std::ceil(kMaxDartsPerPixel * static_cast<float>(tile) * static_cast<float>(tile)));
}

// Every count takes a prefix of one sequence per (tile, seed), as long as any stroke asks for: built once
// and kept on disk, where a sequence per count was built in each process that met a new count (the
// automatic strokes choose one per photo: 0.35 s of a 0.7 s render).
std::shared_future<std::vector<Point>> longest_sequence(int tile, std::uint32_t seed) {
  static std::mutex mutex;
  static std::map<std::pair<int, std::uint32_t>, std::shared_future<std::vector<Point>>> sequences;
  std::lock_guard<std::mutex> lock(mutex);
  auto found = sequences.find({tile, seed});
  if (found == sequences.end()) {
    auto building = std::async(std::launch::async, [tile, seed] {
      // Built only with empty caches, while the render's programs compile on every core (api/
      // program_helper.hpp): at the lowest priority it takes what the compilers leave, not their time. The
      // thread is this task's own, so nothing else runs at that priority.
      ::setpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid)), 19);
      static const BinaryCache disk;
      return cached_poisson_sequence(longest_count(tile), tile, seed, disk);
    });
    found = sequences.emplace(std::make_pair(tile, seed), building.share()).first;
  }
  return found->second;
}
}  // namespace

void start_dart_sequence(int tile, std::uint32_t seed) { longest_sequence(tile, seed); }

const DartSet& dart_set(int count, int tile, int cell, std::uint32_t seed) {
  static std::mutex mutex;
  static std::map<std::tuple<int, int, int, std::uint32_t>, DartSet> cache;
  std::lock_guard<std::mutex> lock(mutex);
  const auto key = std::make_tuple(count, tile, cell, seed);
  if (auto found = cache.find(key); found != cache.end()) return found->second;

  if (count < 1 || count > longest_count(tile))
    throw std::logic_error("dart_set: more darts than the longest sequence holds");
  const std::vector<Point>& sequence = longest_sequence(tile, seed).get();
  const int side = tile / cell;
  std::vector<std::uint32_t> cell_of(static_cast<std::size_t>(count));
  for (std::size_t rank = 0; rank < cell_of.size(); ++rank) {
    const Point& p = sequence[rank];
    const int cx = std::min(side - 1, static_cast<int>(p[0]) / cell);
    const int cy = std::min(side - 1, static_cast<int>(p[1]) / cell);
    cell_of[rank] = static_cast<std::uint32_t>(cy * side + cx);
  }
  DartSet set;
  set.tile = tile;
  set.cell = cell;
  set.cell_first.assign(static_cast<std::size_t>(side) * side + 1, 0);
  for (const std::uint32_t c : cell_of) set.cell_first[c + 1]++;
  std::partial_sum(set.cell_first.begin(), set.cell_first.end(), set.cell_first.begin());
  // A counting sort: each cell's darts in the sequence's order, as a stable sort by cell leaves them, in one
  // pass (the sort took most of a first render's host time for the darts).
  std::vector<std::uint32_t> next(set.cell_first.begin(), set.cell_first.end() - 1);
  set.positions.resize(cell_of.size());
  set.ranks.resize(cell_of.size());
  for (std::uint32_t rank = 0; rank < cell_of.size(); ++rank) {
    const std::uint32_t slot = next[cell_of[rank]]++;
    set.positions[slot] = sequence[rank];
    set.ranks[slot] = rank;
  }
  return cache.emplace(key, std::move(set)).first->second;
}

}  // namespace pastel
