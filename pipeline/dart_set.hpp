#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "host/binary_cache.hpp"

namespace pastel {

using Point = std::array<float, 2>;

// A progressive Poisson-disk sequence on a torus of side `tile`: every prefix is itself well spread
// (weighted sample elimination, Yuksel 2015, eliminating in halving stages). Seeded, host-only.
std::vector<Point> progressive_poisson_sequence(int count, float tile, std::uint32_t seed);

// The same sequence through `disk`: building it is seconds of host time for small strokes, and it depends
// only on (count, tile, seed), so each process after the first reads it back.
std::vector<Point> cached_poisson_sequence(int count, int tile, std::uint32_t seed, const BinaryCache& disk);

// The sequence laid out for the dart kernels: points sorted by (cell, rank) for a grid of `cell`-pixel
// cells, with each point's rank and each cell's first index (cells + 1 entries).
struct DartSet {
  int tile = 0;
  int cell = 0;
  std::vector<Point> positions;
  std::vector<std::uint32_t> ranks;
  std::vector<std::uint32_t> cell_first;
};

// The first `count` points of one sequence per (tile, seed), of the most darts a tile can hold
// (kMaxDartsPerPixel): every count reads the same sequence from disk. Cached per (count, tile, cell, seed):
// a render asks once, a batch shares it.
const DartSet& dart_set(int count, int tile, int cell, std::uint32_t seed);

// Starts reading or building that sequence on a thread of its own, unless the process has it or is at it;
// dart_set waits for it. Renders call it first: where the cache is cold, the second of host work then
// overlaps the kernels' compilation, which PoCL does on one core.
void start_dart_sequence(int tile, std::uint32_t seed);

}  // namespace pastel
