#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"
#include "pipeline/palette.hpp"
#include "pipeline/presets.hpp"
#include "pipeline/regions.hpp"
#include "pipeline/stages/auto_region_stages.hpp"
#include "pipeline/stages/colored_pencil_stage.hpp"
#include "pipeline/stages/composite_stage.hpp"
#include "pipeline/stages/detail_stage.hpp"
#include "pipeline/stages/etf_stage.hpp"
#include "pipeline/stages/lines_stage.hpp"
#include "pipeline/stages/noise_stage.hpp"
#include "pipeline/stages/pencil_stage.hpp"
#include "pipeline/stages/thick_filter_stage.hpp"

namespace pastel {

enum class Style { Pastel, Pencil, PencilClassic, Charcoal, ColoredPencil };

// Parses "pastel", "pencil", "pencil-classic", "charcoal" or "colored-pencil"; throws pastel::Error naming
// them otherwise.
Style parse_style(const std::string& name);
std::string style_name(Style style);

// Pencil lines saturate sooner than pastel's accents, a graphite contour is drawn firmly or not at all, and a
// surround weight nearer 1 lets fainter contours (fur, a soft edge) through: edge recall of the default
// pencil 0.86 at sharpness 120 and ρ 0.99, 0.93 at 300 and 0.995 (seven photos), a few specks on flat floors.
inline LineOptions pencil_lines() {
  LineOptions lines;
  lines.sharpness = 300.0f;
  lines.rho = 0.995f;
  return lines;
}

struct PencilOptions {
  PencilNoiseOptions noise;
  LicOptions lic;
  float outline = 0.5f;  // darkness of the outlines; 0 draws none
  // Kang's coherent lines follow the real contours; the paper's region boundaries draw its segmentation's
  // pixel staircase (blobs, boxes round blurred patches), so they are the option, not the default.
  OutlineSource outline_source = OutlineSource::Lines;
  LineOptions lines = pencil_lines();
  // Normalized gradient under which a pixel is flat and takes its region's direction (0: Sun & Huang's rule).
  float flat_threshold = 0.05f;
  PencilToneOptions tone;
  std::array<float, 3> graphite{0.09f, 0.09f, 0.11f};
};

struct ColoredPencilOptions {
  Palette palette = find_palette("artist-24");
  ColorSearchOptions search;
  float hatch_degrees = 90.0f;  // top strokes against the bottom ones: 0 parallel, 90 cross-hatched
  bool sharp_boundaries = false;
  LicOptions lic{12, 1.0f, false};
  KmCompositeOptions composite;
};

// Everything any style reads; each style uses its part (the pencil styles ignore the stroke presets).
struct StyleOptions {
  // One row per parameter region; row 0 is used wherever the region map does not say otherwise.
  std::vector<StrokeParams> region_strokes{StrokeParams{}};
  // Per pixel, the row of region_strokes it uses; null means row 0 everywhere.
  std::shared_ptr<const std::vector<unsigned char>> region_map;
  // Or the automatic coarse regions (auto_regions.hpp), carried to full resolution on the device.
  std::shared_ptr<const CoarseRegionMap> auto_map;
  // Stroke sizes (l, w, S, T) and the segmentation's minimum size (as an area) are multiplied by this:
  // region_strokes are given at the reference size (presets.hpp: automatic_stroke_scale).
  double stroke_scale = 1.0;
  EtfOptions etf;
  SegmentOptions segment;
  float flat_threshold = 0.03f;  // normalized gradient under which a pixel takes its region's direction
  int layers = 2;
  ColorCoordination coordination;
  float jitter_degrees = 6.0f;
  ThickFilterOptions filter;
  // A thick-filter stage per layer ("thick-filter-0", …), so that a placement can filter the layers on
  // different devices at once. The same picture; on one device a little slower (each stage finds the
  // directions' shares again), so the CLI parts them only where --place names a layer's filter.
  bool filter_layers_apart = false;
  CompositeOptions composite;
  DetailOptions detail;  // the detail pass over pastel and charcoal (strength 0: none)
  LineOptions lines;     // contour accents over pastel and charcoal (strength 0: none)
  PencilOptions pencil;
  ColoredPencilOptions colored;
  std::uint32_t seed = 1;
};

// The pencil preset a pencil style draws with when none is named: pencil-drawn for pencil, pencil-classic
// for pencil-classic.
const PencilPreset& default_pencil_preset(Style style);
// Sets the options a pencil preset holds.
void apply_pencil_preset(const PencilPreset& preset, StyleOptions& options);

// What a render of the style holds per pixel at its peak, on the device and on the host (the decoded photo,
// the picture read back and its encoding).
struct MemoryPerPixel {
  std::size_t device = 0, host = 64;
};

// Throws pastel::Error for options out of range, naming the field as StyleOptions spells it ("etf.radius must
// be in [1, 20]"); front ends map the name to their own (the command line's --etf-radius).
void validate(const StyleOptions& options, ImageSize size);

// Felzenszwalb-Huttenlocher segmentation of "rgb" into "labels", the region table and "boundaries"; the
// region table also needs "gradient" (from the ETF stage). `alongside` adds the stages that need no regions
// (the ETF stage among them): the device runs them while the host merges regions.
void add_segmentation(Graph& graph, ImageSize size, const SegmentOptions& options,
                      const std::function<void()>& alongside);

// The color-pastel graph: load, ETF, segmentation, region directions, darts, bold noise, colour
// coordination, thick filter, paper and layered compositing; "picture" is kept. Charcoal is this graph with
// charcoal_options() applied.
void build_pastel_graph(Graph& graph, std::shared_ptr<const RawImage> image, const StyleOptions& options);

// The pencil graph (Sun & Huang, or with `classic` the LIC filter of Mao et al. it improves on): load, Sobel
// tangents, segmentation, region directions, white noise, LIC, outlines, the graphite layer, paper and
// compositing; "picture" is kept.
void build_pencil_graph(Graph& graph, std::shared_ptr<const RawImage> image, const StyleOptions& options, bool classic);

// Colored pencil (Yamamoto, Mao & Imamiya): segmentation, the best pencil pair per region, per-pixel
// densities, white noise and LIC per layer (the top one at the hatching angle), paper, Kubelka-Munk.
void build_colored_pencil_graph(Graph& graph, std::shared_ptr<const RawImage> image, const StyleOptions& options);

// Charcoal (pastel paper Fig. 19/23): monochrome darker bold noise on one layer.
StyleOptions charcoal_options(StyleOptions options);

// The parts of StyleOptions a style reads beyond what every style does (the photo, seed, paper colour,
// segmentation): the command line refuses an option of a part the chosen style does not read.
enum class OptionPart : unsigned {
  Strokes = 1u << 0,           // stroke sizes and presets, ETF, colour coordination, the thick filter, detail
  Layering = 1u << 1,          // layers, compositing mode, colour rule (charcoal sets its own)
  Grain = 1u << 2,             // paper grain (charcoal sets its own)
  SharpBoundaries = 1u << 3,   // filter.sharp_boundaries
  Lines = 1u << 4,             // flow-line contours
  RegionMaps = 1u << 5,        // a user region map and its presets
  PencilNoise = 1u << 6,       // pencil.noise (pencil-classic's follows the tone)
  PencilShading = 1u << 7,     // variation threshold, LIC step, outline, tone, outline source
  LicLength = 1u << 8,         // pencil.lic.steps or colored.lic.steps
  PencilSearch = 1u << 9,      // the colored-pencil palette, search, hatching and Kubelka-Munk composite
};

// One style: everything the command line, the benchmarks and the tests need to know of it, in one entry
// (style_registry() in styles.cpp).
struct StyleDef {
  Style style;
  const char* name;
  const char* summary;  // for --help
  unsigned reads;       // OptionPart bits
  float line_strength;  // the default darkness of its flow-line contours (--lines); 0 for none
  // Peak memory per pixel: the device figure is the executor's peak at 1024x678 with some margin.
  MemoryPerPixel memory;
  // Seconds per pixel on the reference device of the stages no option makes slower, with reading the photo
  // and writing the picture: a default render's time at 1.5 MP less its stages' reference_seconds.
  double other_seconds_per_pixel;
  void (*build)(Graph& graph, std::shared_ptr<const RawImage> image, const StyleOptions& options);
  bool reads_part(OptionPart part) const { return (reads & static_cast<unsigned>(part)) != 0; }
};

const std::vector<StyleDef>& style_registry();
const StyleDef& style_def(Style style);

void build_graph(Graph& graph, Style style, std::shared_ptr<const RawImage> image, const StyleOptions& options);

struct Rendering {
  FloatImage picture;  // RGB in [0,1]
  std::vector<unsigned char> param_labels;  // with an automatic map: each pixel's stroke row
  RunReport report;
};

// How long a render takes on the reference device (PoCL on 2 x86 cores): the stages whose options raise
// their cost, and a per-pixel figure for the rest. Builds the graph; allocates and runs nothing.
struct RenderEstimate {
  double seconds = 0.0;
  std::string heaviest;  // the stage that takes the most of it
};
RenderEstimate estimate_render(Style style, std::shared_ptr<const RawImage> image, const StyleOptions& options);

// The programs the style's graph builds for the photo, in the order its stages first need them.
std::vector<ProgramKey> render_programs(Style style, std::shared_ptr<const RawImage> image,
                                        const StyleOptions& options);

// Runs the style's graph on the placement's devices (a Runtime: all on it); pass an executor to keep its
// buffers (stage dumps, tests).
Rendering render(const Placement& placement, Style style, std::shared_ptr<const RawImage> image, const StyleOptions& options,
                 Executor* executor = nullptr);

// Reads an RGBA float buffer of `size` back as RGB.
FloatImage read_rgb(Executor& executor, const std::string& buffer, ImageSize size);

}  // namespace pastel
