#pragma once
#include <boost/compute/event.hpp>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/buffer_keys.hpp"
#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"
#include "pipeline/regions.hpp"

namespace pastel {

// Felzenszwalb-Huttenlocher segmentation as five stages, so each step is timed and dumped on its own.

// "rgb" -> "segment-blurred": Gaussian σ of the colour in 0..255 units.
class SegmentBlurStage : public Stage {
 public:
  SegmentBlurStage(ImageSize size, SegmentOptions options, const ImageBufferKey& input = buffers::kRgb)
      : Stage("segment-blur", {input}, {buffers::kSegmentBlurred, buffers::scratch::kSegmentBlurScratch}),
        size_(size),
        options_(options),
        input_(with_layout_of(input, buffers::kRgb)) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  ParameterList parameters() const override { return {{"sigma", std::to_string(options_.sigma)}}; }
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  SegmentOptions options_;
  ImageBufferKey input_;
};

// "segment-blurred" -> "edge-keys", "edge-ids": 4 edges per pixel, quantized weights.
class SegmentEdgesStage : public Stage {
 public:
  SegmentEdgesStage(ImageSize size, SegmentOptions options)
      : Stage("segment-edges", {buffers::kSegmentBlurred}, {buffers::kEdgeKeys, buffers::kEdgeIds}),
        size_(size),
        options_(options) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  SegmentOptions options_;
};

// The sorted edges on their way to the host: the reads are enqueued when the sort is, so the device can go on
// with later, independent stages while the host waits for them and merges regions.
struct SortedEdges {
  std::vector<std::uint32_t> keys, ids;
  std::vector<compute::event> reads;
};

// Stable three-pass 8-bit LSD radix sort of the 24-bit keys, carrying the edge ids; then the reads of both
// into the host ("sorted-edges" on the blackboard).
class SegmentSortStage : public Stage {
 public:
  explicit SegmentSortStage(ImageSize size)
      : Stage("segment-sort", {buffers::kEdgeKeys, buffers::kEdgeIds},
              {buffers::kSortedKeys, buffers::kSortedIds, buffers::scratch::kSortScratchKeys,
               buffers::scratch::kSortScratchIds, buffers::scratch::kSortHistogram}),
        size_(size) {
    writes(board::kSortedEdges);
  }
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
};

// Union-find over the sorted edges on the host, then the min-size pass and compact labels ("labels"). It
// reads them from the host copies the sort started ("sorted-edges"), waiting for those reads only, not for
// the device commands enqueued since; the inputs name the buffers so the order and lifetimes say so too.
class SegmentUnionFindStage : public Stage {
 public:
  // `labels`: the buffer and blackboard name of the result ("labels", or "segment-labels" when reduced).
  SegmentUnionFindStage(ImageSize size, SegmentOptions options, const ImageBufferKey& labels = buffers::kLabels)
      : Stage("segment-union-find", {buffers::kSortedKeys, buffers::kSortedIds}, {labels}),
        size_(size),
        options_(options),
        labels_(with_layout_of(labels, buffers::kLabels)) {
    hold_only(buffers::kSortedKeys);
    hold_only(buffers::kSortedIds);
    reads(board::kSortedEdges);
    writes(board::kRegionCount);
    writes(labels == buffers::kLabels ? board::kLabels : board::kReducedLabels);
  }
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  Affinity affinity() const override { return Affinity::Host; }
  ParameterList parameters() const override {
    return {{"k", std::to_string(options_.k)}, {"min_size", std::to_string(options_.min_size)}};
  }
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  SegmentOptions options_;
  ImageBufferKey labels_;
};

// The labels of a reduced segmentation ("segment-labels", blackboard and buffer) carried to full size by
// nearest pixel ("labels"): pixel (x, y) takes the label of box (x / factor, y / factor).
class SegmentExpandStage : public Stage {
 public:
  SegmentExpandStage(ImageSize small, ImageSize size, int factor)
      : Stage("segment-expand", {buffers::kSegmentLabels}, {buffers::kLabels}),
        small_(small),
        size_(size),
        factor_(factor) {
    hold_only(buffers::kSegmentLabels);
    reads(board::kReducedLabels);
    writes(board::kLabels);
  }
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  Affinity affinity() const override { return Affinity::Host; }
  void run(StageContext& context) override;

 private:
  ImageSize small_, size_;
  int factor_;
};

// The region table (host "regions" on the blackboard; "region-color" and "region-flow" for kernels) and the
// boundary mask ("boundaries").
class SegmentRegionsStage : public Stage {
 public:
  SegmentRegionsStage(ImageSize size, SegmentOptions options)
      : Stage("segment-regions", {buffers::kLabels, buffers::kRgb, buffers::kLuma, buffers::kGradient},
              {buffers::kRegionColor, buffers::kRegionFlow, buffers::kBoundaries}),
        size_(size),
        options_(options) {
    reads(board::kRegionCount);
    reads(board::kLabels);
    writes(board::kRegions);
  }
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  Affinity affinity() const override { return Affinity::Host; }
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  SegmentOptions options_;
};

}  // namespace pastel
