#include "pipeline/styles.hpp"

#include <algorithm>
#include <cmath>

#include "host/error.hpp"
#include "pipeline/buffer_keys.hpp"
#include "pipeline/dart_set.hpp"
#include "pipeline/stages/darts_stage.hpp"
#include "pipeline/stages/directions_stage.hpp"
#include "pipeline/stages/lines_stage.hpp"
#include "pipeline/stages/load_stage.hpp"
#include "pipeline/stages/pencil_stage.hpp"
#include "pipeline/stages/reduce_stage.hpp"
#include "pipeline/stages/segment_stage.hpp"
#include "pipeline/stages/stroke_stage.hpp"

namespace pastel {

namespace {
// The softness of charcoal's tooth: coverage goes from none to full over this much of the paper's height.
constexpr float kCharcoalGrain = 0.25f;

void require(bool ok, const std::string& message) {
  if (!ok) throw Error(message);
}
}  // namespace

const std::vector<StyleDef>& style_registry() {
  using P = OptionPart;
  const auto parts = [](std::initializer_list<OptionPart> list) {
    unsigned bits = 0;
    for (const auto part : list) bits |= static_cast<unsigned>(part);
    return bits;
  };
  const unsigned strokes = parts({P::Strokes, P::SharpBoundaries, P::Lines, P::RegionMaps});
  const unsigned pencil = parts({P::Grain, P::SharpBoundaries, P::PencilShading, P::LicLength});
  // Device memory: the executor's peak at 1024x678 was pastel with its automatic strokes 495 B a pixel, charcoal
  // 323, pencil 102, pencil-classic 141, colored pencil 143. Line strength: charcoal's accents and colored
  // pencil's dark-pencil contours at 0.5 (edge recall 0.47 without them, 0.84 with, on seven photos). Other
  // seconds: from default renders at 1.5 MP of 5.3 s (pastel), 2.2 s (pencil), 5.1 s (colored pencil).
  static const std::vector<StyleDef> registry{
      {Style::Pastel, "pastel", "colour pastel (Yang & Min): bold-noise strokes, the thick filter along the flow, layered",
       strokes | parts({P::Layering, P::Grain}), 0.0f, {560, 64}, 2.8e-6, build_pastel_graph},
      {Style::Pencil, "pencil", "graphite pencil (Sun & Huang): noise smeared by LIC along region directions",
       pencil | parts({P::PencilNoise}), 0.0f, {120, 64}, 1.3e-6,
       [](Graph& graph, std::shared_ptr<const RawImage> image, const StyleOptions& options) {
         build_pencil_graph(graph, std::move(image), options, false);
       }},
      {Style::PencilClassic, "pencil-classic", "graphite pencil: the LIC filter of Mao et al. that Sun & Huang improve on",
       pencil, 0.0f, {160, 64}, 1.3e-6,
       [](Graph& graph, std::shared_ptr<const RawImage> image, const StyleOptions& options) {
         build_pencil_graph(graph, std::move(image), options, true);
       }},
      {Style::Charcoal, "charcoal", "the pastel strokes, monochrome and darker, on one layer", strokes, 0.5f,
       {370, 64}, 2.8e-6,
       [](Graph& graph, std::shared_ptr<const RawImage> image, const StyleOptions& options) {
         build_pastel_graph(graph, std::move(image), charcoal_options(options));
       }},
      {Style::ColoredPencil, "colored-pencil",
       "coloured pencil (Yamamoto, Mao & Imamiya): a pencil pair per region, hatched, Kubelka-Munk",
       parts({P::Grain, P::Lines, P::RegionMaps, P::LicLength, P::PencilSearch}), 0.5f, {170, 64}, 3.3e-6,
       build_colored_pencil_graph}};
  return registry;
}

const StyleDef& style_def(Style style) {
  for (const auto& def : style_registry())
    if (def.style == style) return def;
  throw std::logic_error("a style missing from the registry");
}

Style parse_style(const std::string& name) {
  std::string known;
  for (const auto& def : style_registry()) {
    if (name == def.name) return def.style;
    known += (known.empty() ? "" : ", ") + std::string(def.name);
  }
  throw Error("unknown style '" + name + "' (known: " + known + ")");
}

std::string style_name(Style style) { return style_def(style).name; }

const PencilPreset& default_pencil_preset(Style style) {
  return find_pencil_preset(style == Style::PencilClassic ? "pencil-classic" : "pencil-drawn");
}

void apply_pencil_preset(const PencilPreset& preset, StyleOptions& options) {
  options.pencil.noise.lambda1 = preset.lambda1;
  options.pencil.noise.lambda2 = preset.lambda2;
  options.segment.variation_threshold = preset.variation_threshold;
  options.pencil.noise.min1 = options.pencil.noise.min2 = preset.noise_min;
  options.pencil.lic.steps = preset.lic_steps;
  options.pencil.lic.step = preset.lic_step;
  options.pencil.outline = preset.outline;
  options.pencil.tone.strength = preset.tone;
  options.segment.reduction = preset.segment_reduction;
}

void validate(const StyleOptions& options, ImageSize size) {
  // Edge ids are 4 per pixel in 32 bits.
  require(size.pixels() < (std::size_t{1} << 29), "the image is too large (over 512 megapixels)");
  require(!options.region_strokes.empty() && options.region_strokes.size() <= 256, "between 1 and 256 region presets");
  for (const auto& stroke : options.region_strokes) validate(stroke);
  require(!options.region_map || options.region_map->size() == size.pixels(),
          "the region map must match the image size");
  require(!(options.region_map && options.auto_map), "a region map or an automatic one, not both");
  if (options.auto_map) {
    for (const auto row : options.auto_map->rows) {
      require(row < options.region_strokes.size(), "an automatic region names a stroke row that is not given");
    }
  }
  require(options.composite.grain >= 0.0f && options.composite.grain <= 2.0f, "composite.grain must be in [0, 2]");
  require(options.lines.strength >= 0.0f && options.lines.strength <= 1.0f, "lines.strength must be in [0, 1]");
  require(options.detail.strength >= 0.0f && options.detail.strength <= 1.0f, "detail.strength must be in [0, 1]");
  require(options.stroke_scale > 0.0 && options.stroke_scale <= 20.0, "stroke_scale must be in (0, 20]");
  require(options.etf.radius >= 1 && options.etf.radius <= 20, "etf.radius must be in [1, 20]");
  require(options.etf.iterations >= 0 && options.etf.iterations <= 10, "etf.iterations must be in [0, 10]");
  require(options.segment.sigma >= 0.1f && options.segment.sigma <= 10.0f, "segment.sigma must be in [0.1, 10]");
  require(options.segment.k > 0.0f && options.segment.k <= 1e6f, "segment.k must be in (0, 1e6]");
  require(options.segment.min_size >= 1 && options.segment.min_size <= 1000000, "segment.min_size must be in [1, 1e6]");
  require(options.segment.reduction >= 1 && options.segment.reduction <= 4, "segment.reduction must be in [1, 4]");
  require(options.layers >= 1 && options.layers <= 8, "layers must be in [1, 8]");
  require(options.coordination.strength >= 0.0f && options.coordination.strength <= 1.0f,
          "coordination.strength must be in [0, 1]");
  require(options.jitter_degrees >= 0.0f && options.jitter_degrees <= 90.0f, "jitter_degrees must be in [0, 90]");
  require(options.filter.intensity_sigma > 0.0f && options.filter.intensity_sigma <= 10.0f,
          "filter.intensity_sigma must be in (0, 10]");
  require(options.filter.angle_sigma_ratio > 0.0f && options.filter.angle_sigma_ratio <= 10.0f,
          "filter.angle_sigma_ratio must be in (0, 10]");
  require(options.filter.orientations == 0 ||
              (options.filter.orientations >= 4 && options.filter.orientations <= kMaxFilterOrientations),
          "filter.orientations must be 0 (from S and T) or in [4, 64]");
  require(
      options.filter.intensity_bins == 0 || (options.filter.intensity_bins >= 2 && options.filter.intensity_bins <= 16),
      "filter.intensity_bins must be 0 (from --intensity-sigma) or in [2, 16]");
  const auto& pencil = options.pencil;
  require(pencil.noise.lambda1 >= 0.0f && pencil.noise.lambda1 <= 1.0f, "pencil.noise.lambda1 must be in [0, 1]");
  require(pencil.noise.lambda2 >= 0.0f && pencil.noise.lambda2 <= 1.0f, "pencil.noise.lambda2 must be in [0, 1]");
  for (float level : {pencil.noise.max1, pencil.noise.max2})
    require(level >= 0.0f && level <= 255.0f, "pencil.noise.max must be in [0, 255]");
  for (float level : {pencil.noise.min1, pencil.noise.min2})
    require(level == -1.0f || (level >= 0.0f && level <= 255.0f), "pencil.noise.min must be in [0, 255], or -1 for the region's mean");
  require(pencil.lic.steps >= 0 && pencil.lic.steps <= 200, "pencil.lic.steps must be in [0, 200]");
  require(pencil.lic.step > 0.05f && pencil.lic.step <= 4.0f, "pencil.lic.step must be in (0.05, 4]");
  require(pencil.outline >= 0.0f && pencil.outline <= 1.0f, "pencil.outline must be in [0, 1]");
  require(pencil.tone.strength >= 0.0f && pencil.tone.strength <= 1.0f, "pencil.tone.strength must be in [0, 1]");
  const auto& colored = options.colored;
  require(colored.palette.pencils.size() >= 2 && colored.palette.pencils.size() <= 64,
          "a palette needs 2 to 64 colours");
  require(!colored.search.transparencies.empty(), "at least one transparency");
  // Each one multiplies the search: 8 keep a 24-pencil search within seconds.
  require(colored.search.transparencies.size() <= 8, "colored.search.transparencies takes at most 8 values");
  for (float t : colored.search.transparencies)
    require(t > 0.0f && t < 1.0f, "colored.search.transparencies values must be in (0, 1)");
  require(colored.search.hue_prior >= 0.0f && colored.search.hue_prior <= 4.0f, "colored.search.hue_prior must be in [0, 4]");
  require(colored.hatch_degrees >= -180.0f && colored.hatch_degrees <= 180.0f, "colored.hatch_degrees must be in [-180, 180]");
  require(colored.lic.steps >= 0 && colored.lic.steps <= 200, "colored.lic.steps must be in [0, 200]");
  require(options.segment.variation_threshold >= 0.0f && options.segment.variation_threshold <= 1.0f,
          "segment.variation_threshold must be in [0, 1]");
}

namespace {
// Kang's flow-based DoG into "lines-along": across the flow on the device, then along it by the LIC kernel.
void add_flow_lines(Graph& graph, ImageSize size, const LineOptions& lines) {
  graph.emplace<LinesStage>(size, lines);
  graph.emplace<LicStage>(size, LicOptions{flow_steps(lines.sigma_m), 1.0f, false}, buffers::kLinesAcross,
                          buffers::kEtf, buffers::kLinesAlong);
}
}  // namespace

void add_segmentation(Graph& graph, ImageSize size, const SegmentOptions& options,
                      const std::function<void()>& alongside) {
  const int factor = options.reduction;
  if (factor <= 1) {
    graph.emplace<SegmentBlurStage>(size, options);
    graph.emplace<SegmentEdgesStage>(size, options);
    graph.emplace<SegmentSortStage>(size);
    alongside();
    graph.emplace<SegmentUnionFindStage>(size, options);
  } else {
    // A region of n pixels has n / factor^2 in the reduced photo: k (Felzenszwalb's threshold scale, per
    // pixel count) and the minimum size shrink with it, so the regions cover about what they would at full size.
    const ImageSize small = ReduceStage::reduced(size, factor);
    SegmentOptions reduced = options;
    const float area = static_cast<float>(factor * factor);
    reduced.k = options.k / area;
    reduced.min_size = std::max(1, static_cast<int>(std::lround(static_cast<float>(options.min_size) / area)));
    graph.emplace<ReduceStage>(size, factor, buffers::kSegmentRgb);
    graph.emplace<SegmentBlurStage>(small, reduced, buffers::kSegmentRgb);
    graph.emplace<SegmentEdgesStage>(small, reduced);
    graph.emplace<SegmentSortStage>(small);
    alongside();
    graph.emplace<SegmentUnionFindStage>(small, reduced, buffers::kSegmentLabels);
    graph.emplace<SegmentExpandStage>(small, size, factor);
  }
  graph.emplace<SegmentRegionsStage>(size, options);
}

namespace {
// Where the regions only steer strokes, a full-size segmentation (reduction 1) of a photo of a quarter
// megapixel or more is done at half size instead.
SegmentOptions at_half_size_from_a_quarter_megapixel(SegmentOptions segment, ImageSize size) {
  if (segment.reduction == 1 && size.pixels() >= 512 * 512) segment.reduction = 2;
  return segment;
}
}  // namespace

void build_pastel_graph(Graph& graph, std::shared_ptr<const RawImage> image, const StyleOptions& options) {
  const ImageSize size = image->size;
  std::vector<StrokeParams> strokes;
  for (const auto& stroke : options.region_strokes) strokes.push_back(scale_stroke(stroke, options.stroke_scale));
  const auto rows = stroke_rows(strokes);
  SegmentOptions segment = options.segment;
  segment.min_size = std::max(1, static_cast<int>(std::lround(segment.min_size * options.stroke_scale * options.stroke_scale)));
  // The regions steer the strokes only where the flow is flat, so from a quarter megapixel up they are found
  // on the photo at half size: a third of the segmentation's time, and pictures that differ in at most 1.3%
  // of their pixels by more than 8 of 255 (the seven sample photos, building preset).
  segment = at_half_size_from_a_quarter_megapixel(segment, size);
  graph.emplace<LoadStage>(image, options.composite.paper_color);
  add_segmentation(graph, size, segment, [&] {
    graph.emplace<EtfStage>(size, options.etf);
    graph.emplace<PaperStage>(size, options.seed);
  });
  graph.emplace<DirectionsStage>(size, DirectionRule::Pastel, buffers::kEtf, options.flat_threshold);
  if (options.auto_map) {
    graph.emplace<AutoParamLabelsStage>(size, rows, options.auto_map);
    graph.keep(buffers::kParamLabels);
  } else {
    graph.emplace<StrokeParametersStage>(size, rows, options.region_map);
  }
  const auto grid = dart_grid(size.width, size.height, dart_layout(rows));
  graph.emplace<DartsStage>(size, grid, options.seed);
  graph.emplace<DartShapesStage>(size, grid, options.seed, options.jitter_degrees * static_cast<float>(M_PI) / 180.0f);
  graph.emplace<ColorCoordinationStage>(size, options.layers, options.coordination, options.seed);
  graph.emplace<BoldNoiseStage>(size, options.layers, grid);
  ThickFilterOptions filter = options.filter;
  filter.monochrome = options.coordination.monochrome;  // grey strokes: one channel for the three
  if (options.filter_layers_apart && options.layers > 1) {
    for (int layer = 0; layer < options.layers; ++layer) {
      graph.emplace<ThickFilterStage>(size, 1, filter, rows, buffers::kNoise, buffers::kFilteredLayers[layer], layer);
    }
    graph.emplace<GatherLayersStage>(size, options.layers);
  } else {
    graph.emplace<ThickFilterStage>(size, options.layers, filter, rows);
  }
  // The passes over the layered picture, each reading the last one's result; the final one is "picture".
  const bool refine = options.detail.strength > 0.0f;
  const bool draw_lines = options.lines.strength > 0.0f;
  graph.emplace<CompositeStage>(size, options.layers, options.composite, buffers::kFiltered,
                                refine || draw_lines ? buffers::kLayeredPicture : buffers::kPicture);
  if (refine) {
    DetailOptions detail = options.detail;
    detail.blur_sigma = static_cast<float>(detail.blur_sigma * options.stroke_scale);
    detail.streak_steps = std::max(1, static_cast<int>(std::lround(detail.streak_steps * options.stroke_scale)));
    detail.monochrome = options.coordination.monochrome;
    graph.emplace<DetailMaskStage>(size, detail, options.seed, buffers::kLayeredPicture);
    graph.emplace<LicStage>(size, LicOptions{detail.streak_steps, 1.0f, false}, buffers::kDetailSeeds,
                            buffers::kDirection, buffers::kDetailStreaks, buffers::kDetailMask);
    graph.emplace<DetailCompositeStage>(size, detail, options.composite.grain, buffers::kLayeredPicture,
                                        draw_lines ? buffers::kDetailedPicture : buffers::kPicture);
  }
  if (draw_lines) {
    LineOptions lines = options.lines;
    lines.sigma_c = static_cast<float>(std::max(0.5, lines.sigma_c * options.stroke_scale));
    lines.sigma_m = static_cast<float>(std::max(1.0, lines.sigma_m * options.stroke_scale));
    lines.black = options.coordination.monochrome;
    add_flow_lines(graph, size, lines);
    graph.emplace<LinesCompositeStage>(size, lines, options.composite.grain,
                                       refine ? buffers::kDetailedPicture : buffers::kLayeredPicture,
                                       buffers::kPicture);
  }
  graph.keep(buffers::kPicture);
}

void build_pencil_graph(Graph& graph, std::shared_ptr<const RawImage> image, const StyleOptions& options,
                        bool classic) {
  const ImageSize size = image->size;
  graph.emplace<LoadStage>(image, options.composite.paper_color);
  // No ETF iterations: the per-pixel field is the Sobel tangent itself, as the paper has it.
  EtfOptions sobel = options.etf;
  sobel.iterations = 0;
  const auto source = options.pencil.outline_source;
  const auto& lines = options.pencil.lines;
  // Where the outlines are the lines, the regions steer only the hatching (its directions and noise levels), so
  // a full-size preset's are found at half size from a quarter megapixel up, as pastel's are; with region
  // outlines they keep the preset's size (at half size Sun & Huang's own outlines lost edge recall on seven
  // photos, 0.77 -> 0.73).
  const SegmentOptions segment =
      source == OutlineSource::Lines ? at_half_size_from_a_quarter_megapixel(options.segment, size) : options.segment;
  // The lines need no regions: the device draws them while the host merges regions.
  add_segmentation(graph, size, segment, [&] {
    graph.emplace<EtfStage>(size, sobel);
    graph.emplace<PaperStage>(size, options.seed);
    if (source != OutlineSource::Regions) add_flow_lines(graph, size, lines);
  });
  graph.emplace<DirectionsStage>(size, classic ? DirectionRule::Classic : DirectionRule::Pencil, buffers::kEtf,
                                 options.pencil.flat_threshold, options.seed);
  PencilNoiseOptions noise = options.pencil.noise;
  noise.rule = classic ? NoiseRule::Classic : NoiseRule::Region;
  graph.emplace<PencilNoiseStage>(size, noise, options.seed);
  graph.emplace<LicStage>(size, options.pencil.lic);
  if (source == OutlineSource::Regions) {
    graph.emplace<OutlinesStage>(size, options.pencil.outline);
  } else {
    if (source == OutlineSource::Both)
      graph.emplace<OutlinesStage>(size, options.pencil.outline, buffers::kRegionOutlines);
    graph.emplace<LineOutlinesStage>(size, lines, options.pencil.outline, source == OutlineSource::Both);
  }
  const bool follow_tone = options.pencil.tone.strength > 0.0f;
  if (follow_tone) {
    const auto luma = [](const std::array<float, 3>& c) { return 0.299f * c[0] + 0.587f * c[1] + 0.114f * c[2]; };
    graph.emplace<PencilToneStage>(size, options.pencil.tone, luma(options.pencil.graphite),
                                   luma(options.composite.paper_color));
  }
  graph.emplace<PencilLayerStage>(size, options.pencil.graphite, follow_tone ? buffers::kLicToned : buffers::kLic);
  CompositeOptions composite = options.composite;
  // Graphite darkens the paper in proportion to its density: the tone follows the LIC result linearly.
  composite.mode = Compositing::Alpha;
  graph.emplace<CompositeStage>(size, 1, composite, buffers::kPencilLayer);
  graph.keep(buffers::kPicture);
}

void build_colored_pencil_graph(Graph& graph, std::shared_ptr<const RawImage> image, const StyleOptions& options) {
  const ImageSize size = image->size;
  const auto& colored = options.colored;
  graph.emplace<LoadStage>(image, colored.composite.paper_color);
  EtfOptions sobel = options.etf;
  sobel.iterations = 0;
  add_segmentation(graph, size, options.segment, [&] {
    graph.emplace<EtfStage>(size, sobel);
    graph.emplace<PaperStage>(size, options.seed);
  });
  // Bottom strokes: the texture direction, or a random one per region without one; top strokes turned.
  graph.emplace<DirectionsStage>(size, DirectionRule::Classic, buffers::kEtf, 0.0f, options.seed);
  graph.emplace<DirectionsStage>(size, DirectionRule::Classic, buffers::kEtf, 0.0f, options.seed,
                                 buffers::kDirectionTop, colored.hatch_degrees * static_cast<float>(M_PI) / 180.0f);
  graph.emplace<ColorSearchStage>(size, colored.palette, colored.search);
  graph.emplace<PencilDensitiesStage>(size);
  PencilNoiseOptions noise;
  noise.rule = NoiseRule::Classic;
  graph.emplace<PencilNoiseStage>(size, noise, options.seed ^ 0x0b0770e5u, buffers::kToneBottom, buffers::kNoiseBottom);
  graph.emplace<PencilNoiseStage>(size, noise, options.seed ^ 0x70b0770eu, buffers::kToneTop, buffers::kNoiseTop);
  LicOptions lic = colored.lic;
  lic.sharp_boundaries = colored.sharp_boundaries;
  graph.emplace<LicStage>(size, lic, buffers::kNoiseBottom, buffers::kDirection, buffers::kLicBottom);
  graph.emplace<LicStage>(size, lic, buffers::kNoiseTop, buffers::kDirectionTop, buffers::kLicTop);
  const bool contours = options.lines.strength > 0.0f;
  graph.emplace<KmCompositeStage>(size, colored.palette, colored.composite,
                                  contours ? buffers::kLayeredPicture : buffers::kPicture);
  if (contours) {
    // Dark-pencil contours: the pencil styles' lines, near black, over the coloured layers.
    LineOptions lines = pencil_lines();
    lines.strength = options.lines.strength;
    lines.black = true;
    add_flow_lines(graph, size, lines);
    graph.emplace<LinesCompositeStage>(size, lines, options.composite.grain, buffers::kLayeredPicture,
                                       buffers::kPicture);
  }
  graph.keep(buffers::kPicture);
}

StyleOptions charcoal_options(StyleOptions options) {
  options.layers = 1;
  options.coordination.monochrome = true;
  options.coordination.darker = true;
  options.composite.mode = Compositing::Media;
  options.composite.charcoal = true;
  options.composite.grain = kCharcoalGrain;
  return options;
}

void build_graph(Graph& graph, Style style, std::shared_ptr<const RawImage> image, const StyleOptions& options) {
  style_def(style).build(graph, std::move(image), options);
}

FloatImage read_rgb(Executor& executor, const std::string& buffer, ImageSize size) {
  const auto rgba = executor.read<float>(buffer, 4 * size.pixels());
  FloatImage picture(size, 3);
  for (std::size_t i = 0; i < size.pixels(); ++i) {
    for (int c = 0; c < 3; ++c) picture.data[3 * i + c] = rgba[4 * i + c];
  }
  return picture;
}

RenderEstimate estimate_render(Style style, std::shared_ptr<const RawImage> image, const StyleOptions& options) {
  const auto pixels = static_cast<double>(image->size.pixels());
  Graph graph;
  build_graph(graph, style, std::move(image), options);
  const auto [seconds, heaviest] = graph.reference_seconds();
  return {seconds + style_def(style).other_seconds_per_pixel * pixels, heaviest ? heaviest->name() : std::string()};
}

std::vector<ProgramKey> render_programs(Style style, std::shared_ptr<const RawImage> image,
                                        const StyleOptions& options) {
  Graph graph;
  build_graph(graph, style, std::move(image), options);
  return graph.programs();
}

Rendering render(const Placement& placement, Style style, std::shared_ptr<const RawImage> image, const StyleOptions& options,
                 Executor* executor) {
  validate(*image);
  validate(options, image->size);
  if (style == Style::Pastel || style == Style::Charcoal) start_dart_sequence(kDartTile, options.seed);
  Graph graph;
  build_graph(graph, style, image, options);
  Executor local(placement);
  Executor& run = executor ? *executor : local;
  Rendering rendering;
  rendering.report = run.run(graph);
  rendering.picture = read_rgb(run, buffers::kPicture, image->size);
  if (options.auto_map && (style == Style::Pastel || style == Style::Charcoal)) {
    rendering.param_labels = run.read<unsigned char>(buffers::kParamLabels, image->size.pixels());
  }
  return rendering;
}

}  // namespace pastel
