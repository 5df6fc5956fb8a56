#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"
#include "pipeline/presets.hpp"
#include "pipeline/regions.hpp"
#include "pipeline/stages/composite_stage.hpp"
#include "pipeline/stages/etf_stage.hpp"
#include "pipeline/stages/noise_stage.hpp"
#include "pipeline/stages/thick_filter_stage.hpp"

namespace pastel {

struct PastelOptions {
  // One row per parameter region; row 0 is used wherever the region map does not say otherwise.
  std::vector<StrokeParams> region_strokes{StrokeParams{}};
  // Per pixel, the row of region_strokes it uses; null means row 0 everywhere.
  std::shared_ptr<const std::vector<unsigned char>> region_map;
  EtfOptions etf;
  SegmentOptions segment;
  float flat_threshold = 0.03f;  // normalized gradient under which a pixel takes its region's direction
  int layers = 2;
  ColorCoordination coordination;
  float jitter_degrees = 6.0f;
  ThickFilterOptions filter;
  CompositeOptions composite;
  std::uint32_t seed = 1;
};

// Throws pastel::Error for options out of range.
void validate(const PastelOptions& options, ImageSize size);

// Felzenszwalb-Huttenlocher segmentation of "rgb" into "labels", the region table and "boundaries"; the
// region table also needs "gradient" (from the ETF stage).
void add_segmentation(Graph& graph, ImageSize size, const SegmentOptions& options);

// The color-pastel graph: load, ETF, segmentation, region directions, darts, bold noise, colour
// coordination, thick filter, paper and layered compositing; "picture" is kept.
void build_pastel_graph(Graph& graph, std::shared_ptr<const RawImage> image, const PastelOptions& options);

struct Rendering {
  FloatImage picture;  // RGB in [0,1]
  RunReport report;
};

// Runs the graph on `runtime`; pass an executor to keep its buffers (stage dumps, tests).
Rendering render_pastel(Runtime& runtime, std::shared_ptr<const RawImage> image, const PastelOptions& options,
                        Executor* executor = nullptr);

// Reads an RGBA float buffer of `size` back as RGB.
FloatImage read_rgb(Runtime& runtime, compute::buffer& buffer, ImageSize size);

}  // namespace pastel
