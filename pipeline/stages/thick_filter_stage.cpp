#include "pipeline/stages/thick_filter_stage.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <utility>

#include "host/error.hpp"
#include "pipeline/bilateral_levels.hpp"
#include "pipeline/buffer_keys.hpp"
#include "pipeline/stages/stage_util.hpp"

namespace pastel {

namespace scratch = buffers::scratch;

namespace {
constexpr int kIntensitySteps = 1024;
constexpr int kCoefficientSteps = 256;
constexpr double kOrientationsPerAspect = 1.15;
constexpr std::size_t kMaxAngles = 16;   // angular samples per stroke row: 2 ceil(90 / 15) + 1 at the defaults
constexpr std::size_t kColumnStrip = 8;  // columns per work-item of the column box
// The exact filter's work, in samples over the whole image: about 90 s at the 180M samples/s measured on a
// 2-core x86 CPU (PoCL), a few seconds on a GPU.
constexpr double kMaxExactFilterSamples = 1.6e10;
constexpr double kMeasuredExactSamplesPerSecond = 1.8e8;
// The fast filter's time per pixel on that CPU, fitted to six runs at 1.5 MP (within 15%; 24 passes of 9
// planes at 6 levels: 0.93 s, 128 passes at 16 levels: 5.7 s): the cross box per pass and plane, the
// running sums per pass, plane and level, the level fit per plane and level.
constexpr double kFastSecondsPerPassPlane = 6.1e-10;
constexpr double kFastSecondsPerPassPlaneLevel = 1.3e-10;
constexpr double kFastSecondsPerPlaneLevel = 5.0e-9;

// Angular samples per stroke row, as both filters take them: 2 ceil(τ / step) + 1 over [-τ, τ].
int angular_samples(float spread, float step) {
  return spread > 0.0f ? 2 * static_cast<int>(std::ceil(spread / step)) + 1 : 1;
}


// One direction of the fast filter: its digital lines and the axis-parallel box under them.
struct DirectionPass {
  int k = 0;
  bool x_major = true;
  float slope = 0.0f;  // minor coordinate per major step
  int half_length = 0;
  int cross_radius = 0;
  float count_scale = 1.0f;
};

DirectionPass direction_pass(int k, int orientations, int along, int across) {
  const double angle = M_PI * k / orientations;
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  DirectionPass pass;
  pass.k = k;
  pass.x_major = std::abs(c) >= std::abs(s);
  const double major = pass.x_major ? std::abs(c) : std::abs(s);
  const double slope = pass.x_major ? s / c : c / s;
  // cos(π/2) is 6e-17, not 0: an axis-parallel direction gets an exactly flat line.
  pass.slope = std::abs(slope) < 1e-9 ? 0.0f : static_cast<float>(slope);
  // A major step is 1 / major pixels long, and the axis-parallel side is 1 / major times the box's width.
  pass.half_length = static_cast<int>(std::lround(along * major));
  pass.cross_radius = static_cast<int>(std::lround(across / major));
  pass.count_scale = static_cast<float>((2.0 * along + 1) * (2.0 * across + 1) /
                                        ((2.0 * pass.half_length + 1) * (2.0 * pass.cross_radius + 1)));
  return pass;
}

// The stroke rows sharing one (S, T): their directions, ordered so that those sharing an axis and radius
// share one cross box.
struct DirectionGroup {
  int along = 0, across = 0;
  std::vector<DirectionPass> passes;
};

// Appends the steps every line of `pass` takes across a band of `majors` major positions from `origin` on:
// (pixel at major m less the line's first, minor offset round((m + origin) slope)), in 16.16 fixed point so
// that every band and device rounds alike.
void append_line_steps(std::vector<cl_int2>& steps, const DirectionPass& pass, int width, int majors, int origin) {
  const int slope_fixed = static_cast<int>(std::round(pass.slope * 65536.0f));
  for (int m = 0; m < majors; ++m) {
    const auto minor = static_cast<int>((std::int64_t{m + origin} * slope_fixed + 32768) >> 16);
    steps.push_back(cl_int2{{pass.x_major ? minor * width + m : m * width + minor, minor}});
  }
}

std::vector<DirectionGroup> direction_groups(const std::vector<StrokeRow>& rows, int fixed_orientations) {
  std::set<std::pair<int, int>> distinct;
  for (const auto& row : rows) distinct.insert({static_cast<int>(row.values[2]), static_cast<int>(row.values[3])});
  std::vector<DirectionGroup> groups;
  for (const auto& [along, across] : distinct) {
    DirectionGroup group{along, across, {}};
    const int orientations = fixed_orientations > 0 ? fixed_orientations : default_orientations(along, across);
    for (int k = 0; k < orientations; ++k) group.passes.push_back(direction_pass(k, orientations, along, across));
    std::stable_sort(group.passes.begin(), group.passes.end(), [](const DirectionPass& a, const DirectionPass& b) {
      return std::make_pair(a.x_major, a.cross_radius) < std::make_pair(b.x_major, b.cross_radius);
    });
    groups.push_back(std::move(group));
  }
  return groups;
}
}  // namespace

namespace {
// A stage per layer keeps scratch of its own: the layer's number after each scratch buffer's name.
std::string scratch_suffix(const ImageBufferKey& target, int first_layer) {
  return target == buffers::kFiltered ? std::string() : "-" + std::to_string(first_layer);
}

std::vector<std::string> scratch_names(const ImageBufferKey& target, const std::string& suffix) {
  std::vector<std::string> names{target};
  for (const std::string name :
       {scratch::kThickFilterWeights.name, scratch::kBandNoise.name, scratch::kBandLuma.name,
        scratch::kBandDirection.name, scratch::kBandParamLabels.name, scratch::kOrientedWeighted.name,
        scratch::kOrientedBoxed.name, scratch::kOrientedShares.name, scratch::kOrientedShareMasks.name,
        scratch::kOrientedAngles.name, scratch::kOrientedAngleCounts.name, scratch::kOrientedCoefficients.name,
        scratch::kOrientedSums.name, scratch::kOrientedLineSteps.name}) {
    names.push_back(name + suffix);
  }
  return names;
}
}  // namespace

int default_orientations(int along, int across) {
  const double ratio = (2.0 * along + 1) / (2.0 * across + 1);
  return std::clamp(static_cast<int>(std::lround(kOrientationsPerAspect * ratio)), 12, 24);
}

FilterMethod parse_filter_method(const std::string& name) {
  if (name == "exact") return FilterMethod::Exact;
  if (name == "fast") return FilterMethod::Fast;
  throw Error("unknown thick filter '" + name + "' (exact, fast)");
}

ThickFilterStage::ThickFilterStage(ImageSize size, int layers, ThickFilterOptions options, std::vector<StrokeRow> rows,
                                   const ImageBufferKey& source, const ImageBufferKey& target, int first_layer)
    : Stage(target == buffers::kFiltered ? std::string("thick-filter") : "thick-filter-" + std::to_string(first_layer),
            {source, buffers::kLuma, buffers::kDirection, buffers::kParamLabels, buffers::kStrokes, buffers::kLabels},
            scratch_names(target, scratch_suffix(target, first_layer))),
      size_(size),
      layers_(layers),
      first_layer_(first_layer),
      options_(options),
      rows_(std::move(rows)),
      source_(with_layout_of(source, buffers::kNoise)),
      target_(with_layout_of(target, buffers::kFiltered)),
      scratch_suffix_(scratch_suffix(target, first_layer)) {
  if (exact()) {
    refuse_exact_work_beyond_bound();
  } else {
    refuse_unresolved_intensity_sigma();
  }
}

std::pair<double, const StrokeRow*> ThickFilterStage::exact_samples() const {
  const float step = options_.angle_step_degrees * static_cast<float>(M_PI) / 180.0f;
  double most = 0.0;
  const StrokeRow* heaviest = nullptr;
  for (const auto& row : rows_) {
    const double samples = angular_samples(row.values[4], step) * (2.0 * row.values[2] + 1) * (2.0 * row.values[3] + 1);
    if (samples > most) most = samples, heaviest = &row;
  }
  return {most * static_cast<double>(size_.pixels()), heaviest};
}

double ThickFilterStage::reference_seconds() const {
  if (exact()) return exact_samples().first / kMeasuredExactSamplesPerSecond;
  double passes = 0.0;
  for (const auto& group : direction_groups(rows_, options_.orientations)) passes += static_cast<double>(group.passes.size());
  const double planes = static_cast<double>(plane()), bins = static_cast<double>(levels());
  const double per_pixel = kFastSecondsPerPassPlane * passes * planes +
                           kFastSecondsPerPassPlaneLevel * passes * planes * bins + kFastSecondsPerPlaneLevel * planes * bins;
  return per_pixel * static_cast<double>(size_.pixels());
}

void ThickFilterStage::refuse_exact_work_beyond_bound() const {
  const auto [total, heaviest] = exact_samples();
  if (total <= kMaxExactFilterSamples) return;
  const auto& v = heaviest->values;
  throw Error("the exact thick filter would take " + rounded(total, 2) + " samples at S " + rounded(v[2], 4) + ", T " +
              rounded(v[3], 4) + ", tau " + rounded(v[4] * 180.0 / M_PI, 3) + " on " + std::to_string(size_.width) +
              "x" + std::to_string(size_.height) + " (about " + duration_words(total / kMeasuredExactSamplesPerSecond) +
              " on a 2-core CPU); it takes at most " + rounded(kMaxExactFilterSamples, 2) +
              ": use --filter fast or a smaller -S, -T or --tau");
}

void ThickFilterStage::refuse_unresolved_intensity_sigma() const {
  const double sigma = options_.intensity_sigma;
  const double error = worst_range_weight_error(fit_bilateral_levels(sigma, levels(), kCoefficientSteps), sigma);
  if (error <= kMaxRangeWeightError) return;
  throw Error("the fast thick filter cannot resolve --intensity-sigma " + rounded(sigma, 3) + " with " +
              std::to_string(levels()) + " levels (its weight would be off by up to " + rounded(error, 2) +
              "; at " + std::to_string(levels()) + " levels it must be at least " +
              rounded(finest_resolved_sigma(levels(), kMaxRangeWeightError), 2) +
              "): use --filter exact, a larger --intensity-sigma or more --filter-bins (at most 16)");
}

int ThickFilterStage::largest_orientations() const {
  std::size_t largest = 1;
  for (const auto& group : direction_groups(rows_, options_.orientations))
    largest = std::max(largest, group.passes.size());
  return static_cast<int>(largest);
}

std::size_t ThickFilterStage::fast_bytes_per_pixel() const {
  const std::size_t inputs = 16 * static_cast<std::size_t>(layers_) + sizeof(float) + 2 * sizeof(float) + 1;
  const auto orientations = static_cast<std::size_t>(largest_orientations());
  // A share and a bit of its mask per direction.
  return inputs + 2 * sizeof(cl_half) * level_vectors() * 8 + sizeof(cl_half) * orientations + (orientations + 7) / 8 +
         sizeof(float) * plane();
}

std::size_t ThickFilterStage::line_steps() const {
  const int rows = std::min(size_.height, band_rows() + 2 * halo_rows());
  std::size_t steps = 0;
  for (const auto& group : direction_groups(rows_, options_.orientations))
    for (const auto& pass : group.passes) steps += static_cast<std::size_t>(pass.x_major ? size_.width : rows);
  return steps;
}

int ThickFilterStage::halo_rows() const {
  int halo = 0;
  for (const auto& row : rows_) {
    const double along = row.values[2], across = row.values[3];
    halo = std::max(halo, static_cast<int>(along + std::ceil(across * M_SQRT2)) + 2);
  }
  return halo;
}

int ThickFilterStage::band_rows() const {
  const std::size_t row_bytes = fast_bytes_per_pixel() * static_cast<std::size_t>(size_.width);
  const int fitting = static_cast<int>(options_.band_bytes / row_bytes) - 2 * halo_rows();
  // Bands much thinner than their halo would redo most rows: never thinner than the halo (or 8 rows).
  const int thinnest = std::max(8, halo_rows());
  return std::clamp(fitting, thinnest, std::max(size_.height, thinnest));
}

std::vector<BufferSpec> ThickFilterStage::specs(const Blackboard&) const {
  const ImageSize band =
      exact() ? ImageSize{1, 1} : ImageSize{size_.width, std::min(size_.height, band_rows() + 2 * halo_rows())};
  const ImageSize copies = exact() || single_band() ? ImageSize{1, 1} : band;
  std::vector<BufferSpec> specs{
      target_.spec(size_, layers_),
      scratch::kThickFilterWeights.spec(kIntensitySteps + 1),
      scratch::kBandNoise.spec(copies, layers_),
      scratch::kBandLuma.spec(copies),
      scratch::kBandDirection.spec(copies),
      scratch::kBandParamLabels.spec(copies),
      scratch::kOrientedWeighted.spec(band.pixels() * level_vectors() * 8),
      scratch::kOrientedBoxed.spec(band.pixels() * level_vectors() * 8),
      scratch::kOrientedShares.spec(band.pixels() * static_cast<std::size_t>(largest_orientations())),
      scratch::kOrientedShareMasks.spec((band.pixels() + 7) / 8 * static_cast<std::size_t>(largest_orientations())),
      scratch::kOrientedAngles.spec(kMaxAngles * rows_.size()),
      scratch::kOrientedAngleCounts.spec(rows_.size()),
      scratch::kOrientedCoefficients.spec((kCoefficientSteps + 1) * static_cast<std::size_t>(levels())),
      scratch::kOrientedSums.spec(band.pixels() * plane()),
      scratch::kOrientedLineSteps.spec(exact() ? 1 : line_steps())};
  for (std::size_t k = 1; k < specs.size(); ++k) specs[k].name += scratch_suffix_;
  return specs;
}

ParameterList ThickFilterStage::parameters() const {
  return {{"method", exact() ? "exact" : "fast"},
          {"angle_step_degrees", std::to_string(options_.angle_step_degrees)},
          {"angle_sigma_ratio", std::to_string(options_.angle_sigma_ratio)},
          {"intensity_sigma", std::to_string(options_.intensity_sigma)},
          {"sharp_boundaries", options_.sharp_boundaries ? "true" : "false"},
          {"orientations", options_.orientations > 0 ? std::to_string(options_.orientations) : "per (S, T)"},
          {"sample_offset", std::to_string(options_.sample_offset)},
          {"intensity_bins", std::to_string(levels())},
          {"monochrome", options_.monochrome ? "true" : "false"}};
}

int ThickFilterStage::levels() const {
  return options_.intensity_bins > 0 ? options_.intensity_bins : default_bilateral_levels(options_.intensity_sigma);
}

std::vector<ProgramKey> ThickFilterStage::programs() const { return {program()}; }

ProgramKey ThickFilterStage::program() const {
  if (exact()) {
    std::string defines =
        "-DLAYERS=" + std::to_string(layers_) + " -DINTENSITY_STEPS=" + std::to_string(kIntensitySteps);
    if (options_.sharp_boundaries) defines += " -DSHARP_BOUNDARIES";
    return {"thick_filter.cl", defines};
  }
  return {"oriented_box.cl", "-DLAYERS=" + std::to_string(layers_) + " -DBINS=" + std::to_string(levels()) +
                                 " -DMAX_ORIENTATIONS=" + std::to_string(kMaxFilterOrientations) +
                                 " -DMAX_ANGLES=" + std::to_string(kMaxAngles) + " -DCOEFFICIENT_STEPS=" +
                                 std::to_string(kCoefficientSteps) + " -DCOLUMN_STRIP=" + std::to_string(kColumnStrip) +
                                 (options_.monochrome ? " -DMONOCHROME" : "")};
}

void ThickFilterStage::run(StageContext& context) {
  if (exact()) {
    run_exact(context);
  } else {
    run_fast(context);
  }
}

void ThickFilterStage::run_exact(StageContext& context) {
  std::vector<float> weights(kIntensitySteps + 1);
  const double sigma = options_.intensity_sigma;
  for (int k = 0; k <= kIntensitySteps; ++k) {
    const double delta = static_cast<double>(k) / kIntensitySteps;
    weights[static_cast<std::size_t>(k)] = static_cast<float>(std::exp(-delta * delta / (2.0 * sigma * sigma)));
  }
  upload(context, own(scratch::kThickFilterWeights), weights);
  auto kernel = context.kernel(program(), "thick_filter");
  kernel.set_args(context.buffer(source_), context.buffer(buffers::kLuma), context.buffer(buffers::kDirection),
                  context.buffer(buffers::kParamLabels), context.buffer(buffers::kStrokes),
                  context.buffer(buffers::kLabels), size_.width, size_.height,
                  options_.angle_step_degrees * static_cast<float>(M_PI) / 180.0f, options_.angle_sigma_ratio,
                  options_.sample_offset, context.buffer(own(scratch::kThickFilterWeights)), first_layer_,
                  context.buffer(target_));
  context.launch(kernel, static_cast<std::size_t>(size_.width), static_cast<std::size_t>(size_.height));
}

void ThickFilterStage::run_fast(StageContext& context) {
  upload(context, own(scratch::kOrientedCoefficients),
         fit_bilateral_levels(options_.intensity_sigma, levels(), kCoefficientSteps).coefficients);
  std::vector<cl_float2> angles(kMaxAngles * rows_.size(), cl_float2{{0.0f, 0.0f}});
  std::vector<cl_int> angle_counts(rows_.size(), 1);
  const float step = options_.angle_step_degrees * static_cast<float>(M_PI) / 180.0f;
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const float spread = rows_[r].values[4];
    const int count = angular_samples(spread, step);
    if (count > static_cast<int>(kMaxAngles)) throw Error("thick filter: more than 16 angular samples per stroke");
    const float sigma = options_.angle_sigma_ratio * spread;
    angle_counts[r] = count;
    for (int a = 0; a < count; ++a) {
      const float theta =
          count > 1 ? -spread + 2.0f * spread * static_cast<float>(a) / static_cast<float>(count - 1) : 0.0f;
      const float weight = count > 1 ? std::exp(-theta * theta / (2.0f * sigma * sigma)) : 1.0f;
      angles[r * kMaxAngles + static_cast<std::size_t>(a)] = cl_float2{{theta, weight}};
    }
  }
  upload(context, own(scratch::kOrientedAngles), angles);
  upload(context, own(scratch::kOrientedAngleCounts), angle_counts);
  const ProgramKey fast = program();
  auto weigh = context.kernel(fast, "weighted_samples");
  auto row_box = context.kernel(fast, "row_box");
  auto column_box = context.kernel(fast, "column_box");
  auto shares = context.kernel(fast, "direction_shares");
  auto accumulate = context.kernel(fast, "oriented_accumulate");
  auto normalize = context.kernel(fast, "oriented_normalize");
  auto& boxed = context.buffer(own(scratch::kOrientedBoxed));
  auto& sums = context.buffer(own(scratch::kOrientedSums));
  const float inverse_two_sigma_squared = 1.0f / (2.0f * options_.intensity_sigma * options_.intensity_sigma);
  const auto groups = direction_groups(rows_, options_.orientations);

  const std::size_t width = static_cast<std::size_t>(size_.width);
  const auto copy_rows = [&](const std::string& from, const std::string& to, std::size_t bytes_per_pixel,
                             int first_plane, int planes, int top, int rows, int band_rows_held) {
    for (int plane = 0; plane < planes; ++plane) {
      const std::size_t source_offset =
          (static_cast<std::size_t>(first_plane + plane) * size_.pixels() + top * width) * bytes_per_pixel;
      const std::size_t target_offset = static_cast<std::size_t>(plane) * band_rows_held * width * bytes_per_pixel;
      context.copy(context.buffer(from), context.buffer(to), source_offset, target_offset, rows * width * bytes_per_pixel);
    }
  };
  const int band = band_rows(), halo = halo_rows();
  const int held_rows = std::min(size_.height, band + 2 * halo);
  const bool in_place = single_band();
  auto& noise = context.buffer(in_place ? source_ : own(scratch::kBandNoise));
  auto& luma = context.buffer(in_place ? buffers::kLuma : own(scratch::kBandLuma));
  auto& direction = context.buffer(in_place ? buffers::kDirection : own(scratch::kBandDirection));
  auto& param_labels = context.buffer(in_place ? buffers::kParamLabels : own(scratch::kBandParamLabels));
  for (int first = 0; first < size_.height; first += band) {
    const int last = std::min(size_.height, first + band);
    const int top = std::max(0, first - halo);
    const int rows = std::min(size_.height, last + halo) - top;
    const int band_pixels = rows * size_.width;
    if (!in_place) {
      copy_rows(source_, own(scratch::kBandNoise), sizeof(float) * 4, first_layer_, layers_, top, rows, held_rows);
      copy_rows(buffers::kLuma, own(scratch::kBandLuma), sizeof(float), 0, 1, top, rows, held_rows);
      copy_rows(buffers::kDirection, own(scratch::kBandDirection), sizeof(float) * 2, 0, 1, top, rows, held_rows);
      copy_rows(buffers::kParamLabels, own(scratch::kBandParamLabels), 1, 0, 1, top, rows, held_rows);
    }
    const float zero = 0.0f;
    context.fill(sums, &zero, sizeof(zero), 0, sums.size());
    // In place, the layers are those of the whole noise from the first one on; a band's copy starts there.
    const int layer_stride = held_rows * size_.width;
    weigh.set_args(noise, in_place ? first_layer_ * layer_stride : 0, luma, band_pixels, layer_stride,
                   inverse_two_sigma_squared, context.buffer(own(scratch::kOrientedWeighted)));
    // Work-items hold CHANNELS floats each: a fixed group keeps PoCL from putting thousands of them on one
    // thread's stack (8 layers at 16 levels overflowed it), as for the shares below.
    context.launch(weigh, static_cast<std::size_t>(band_pixels + 7) / 8, 0, 16);
    std::vector<cl_int2> steps;
    for (const auto& group : groups) {
      for (const auto& pass : group.passes)
        append_line_steps(steps, pass, size_.width, pass.x_major ? size_.width : rows, pass.x_major ? 0 : top);
    }
    upload(context, own(scratch::kOrientedLineSteps), steps);
    std::size_t first_step = 0;
    for (const auto& group : groups) {
      const auto& passes = group.passes;
      shares.set_args(direction, param_labels, context.buffer(buffers::kStrokes), band_pixels, group.along,
                      group.across, static_cast<int>(passes.size()), context.buffer(own(scratch::kOrientedAngles)),
                      context.buffer(own(scratch::kOrientedAngleCounts)), context.buffer(own(scratch::kOrientedShares)),
                      context.buffer(own(scratch::kOrientedShareMasks)));
      // A work-item holds 8 x MAX_ORIENTATIONS floats: PoCL gives each of a group's work-items its own copy on
      // one thread's stack, and the 4096 it picks by itself for some sizes (512x512) overflowed that stack.
      context.launch(shares, static_cast<std::size_t>(band_pixels + 7) / 8, 0, 16);
      for (std::size_t p = 0; p < passes.size(); ++p) {
        const DirectionPass& pass = passes[p];
        if (p == 0 || pass.x_major != passes[p - 1].x_major || pass.cross_radius != passes[p - 1].cross_radius) {
          // Lines closer to horizontal have vertical short sides.
          auto& box = pass.x_major ? column_box : row_box;
          box.set_args(context.buffer(own(scratch::kOrientedWeighted)), size_.width, rows, pass.cross_radius, boxed);
          context.launch(box, pass.x_major ? (width + kColumnStrip - 1) / kColumnStrip : static_cast<std::size_t>(rows),
                         0, 8);
        }
        // Lines minor = line + round((major + origin) slope) that cross the band, one spare on each side.
        const int majors = pass.x_major ? size_.width : rows;
        const int minors = pass.x_major ? rows : size_.width;
        const int origin = pass.x_major ? 0 : top;
        const double ends[2] = {std::round(static_cast<double>(origin) * pass.slope),
                                std::round(static_cast<double>(origin + majors - 1) * pass.slope)};
        const int low = static_cast<int>(std::min(ends[0], ends[1])),
                  high = static_cast<int>(std::max(ends[0], ends[1]));
        accumulate.set_args(boxed, luma, context.buffer(own(scratch::kOrientedShares)), size_.width, rows,
                            pass.x_major ? 1 : 0, pass.slope, origin, context.buffer(own(scratch::kOrientedLineSteps)),
                            static_cast<int>(first_step), -high - 1, pass.half_length, pass.k, pass.count_scale,
                            context.buffer(own(scratch::kOrientedCoefficients)),
                            context.buffer(own(scratch::kOrientedShareMasks)), sums);
        context.launch(accumulate, static_cast<std::size_t>(minors + high - low + 2), 0, 4);
        first_step += static_cast<std::size_t>(majors);
      }
    }
    const int interior = (last - first) * size_.width;
    normalize.set_args(sums, (first - top) * size_.width, interior, first * size_.width,
                       static_cast<int>(size_.pixels()), context.buffer(target_));
    context.launch(normalize, static_cast<std::size_t>(interior));
  }
}

namespace {
std::vector<std::string> filtered_layers(int layers) {
  if (layers < 1 || layers > static_cast<int>(std::size(buffers::kFilteredLayers))) {
    throw std::logic_error("gather-layers: no key for so many layers");
  }
  return {std::begin(buffers::kFilteredLayers), std::begin(buffers::kFilteredLayers) + layers};
}
}  // namespace

GatherLayersStage::GatherLayersStage(ImageSize size, int layers)
    : Stage("gather-layers", filtered_layers(layers), {buffers::kFiltered}), size_(size), layers_(layers) {}

std::vector<BufferSpec> GatherLayersStage::specs(const Blackboard&) const {
  return {buffers::kFiltered.spec(size_, layers_)};
}

void GatherLayersStage::run(StageContext& context) {
  const std::size_t layer_bytes = buffers::kFiltered.spec(size_).bytes;
  for (int l = 0; l < layers_; ++l) {
    context.copy(context.buffer(buffers::kFilteredLayers[l]), context.buffer(buffers::kFiltered), 0,
                 static_cast<std::size_t>(l) * layer_bytes, layer_bytes);
  }
}

}  // namespace pastel
