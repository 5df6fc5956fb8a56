#pragma once
#include <memory>
#include <vector>

#include "host/device.hpp"
#include "pipeline/image.hpp"
#include "pipeline/styles.hpp"

namespace pastel {

// Absolute differences of one channel, in 1/255 units.
struct ChannelError {
  double mean = 0.0;
  double p99 = 0.0;
};

// The fast thick filter against the exact one on the same inputs (every stage before the filter is
// deterministic, so both see identical noise).
struct FilterAccuracy {
  // Per layer: premultiplied colour d·c (r, g, b) and density d, 4 per layer.
  std::vector<ChannelError> filtered;
  std::vector<ChannelError> picture;  // the composited picture, r, g, b
  // The exact filter against itself with its sampling lattice moved by a third of a pixel: how much any
  // result owes to nearest-pixel rounding, the floor an approximation is measured against.
  std::vector<ChannelError> floor_filtered;
  std::vector<ChannelError> floor_picture;
  double exact_ms = 0.0;  // the filter stage's time in each run
  double fast_ms = 0.0;
};

// Renders `image` with the pastel graph, `options.filter.method` set to Exact and Fast (and with
// `with_floor`, Exact again at a shifted lattice).
FilterAccuracy compare_filters(Runtime& runtime, std::shared_ptr<const RawImage> image, StyleOptions options,
                               bool with_floor = false);

// Per-channel errors of `got` against `want`, both interleaved with `channels` values per pixel in [0, 1].
std::vector<ChannelError> channel_errors(const std::vector<float>& got, const std::vector<float>& want, int channels);

}  // namespace pastel
