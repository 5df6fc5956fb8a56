#include "pipeline/stages/pencil_stage.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <boost/compute/types/fundamental.hpp>

#include "pipeline/stages/reduce_stage.hpp"
#include "pipeline/stages/stage_util.hpp"

namespace pastel {

namespace {
const ProgramKey kPencilProgram{"pencil.cl", ""};
}  // namespace

ProgramKey LicStage::program() const { return {"lic.cl", options_.sharp_boundaries ? "-DSHARP_BOUNDARIES" : ""}; }

namespace scratch = buffers::scratch;

std::vector<BufferSpec> PencilNoiseStage::specs(const Blackboard&) const { return {output_.spec(size_)}; }

ParameterList PencilNoiseStage::parameters() const {
  return {{"rule", options_.rule == NoiseRule::Region ? "region" : "classic"},
          {"lambda1", std::to_string(options_.lambda1)},
          {"lambda2", std::to_string(options_.lambda2)}};
}

std::vector<ProgramKey> PencilNoiseStage::programs() const { return {kPencilProgram}; }

void PencilNoiseStage::run(StageContext& context) {
  auto kernel = context.kernel(kPencilProgram, "pencil_noise");
  kernel.set_args(context.buffer(tone_), context.buffer(buffers::kLabels), context.buffer(buffers::kRegionColor),
                  static_cast<int>(size_.pixels()), seed_, options_.lambda1, options_.lambda2, options_.max1,
                  options_.max2, options_.min1, options_.min2, static_cast<int>(options_.rule == NoiseRule::Classic),
                  context.buffer(output_));
  context.launch(kernel, size_.pixels());
}

namespace {
// Per sample of a streamline, two per step (--lic-length 100 at 1.5 MP: 1.09 s).
constexpr double kSecondsPerLicSample = 3.6e-9;
}  // namespace

double LicStage::reference_seconds() const {
  return kSecondsPerLicSample * (2.0 * options_.steps + 1) * static_cast<double>(size_.pixels());
}

std::vector<BufferSpec> LicStage::specs(const Blackboard&) const {
  return {output_.spec(size_), image_buffer(samples_of(output_), size_, 4 * sizeof(float))};
}

ParameterList LicStage::parameters() const {
  return {{"steps", std::to_string(options_.steps)}, {"step", std::to_string(options_.step)}};
}

std::vector<ProgramKey> LicStage::programs() const { return {program()}; }

void LicStage::run(StageContext& context) {
  auto& samples = context.buffer(samples_of(output_));
  auto pack = context.kernel(program(), "lic_samples");
  // Without sharp boundaries the kernel reads no labels: the noise stands in for the argument.
  auto& labels = context.buffer(options_.sharp_boundaries ? buffers::kLabels : noise_);
  pack.set_args(context.buffer(noise_), context.buffer(field_), labels, static_cast<int>(size_.pixels()), samples);
  context.launch(pack, size_.pixels());
  auto kernel = context.kernel(program(), "line_integral_convolution");
  // Everywhere, the kernel reads no mask: the noise stands in for the argument.
  const bool everywhere = only_where_.empty();
  kernel.set_args(samples, context.buffer(everywhere ? std::string(noise_) : only_where_), static_cast<int>(everywhere),
                  size_.width, size_.height, options_.steps, options_.step, context.buffer(output_));
  context.launch(kernel, static_cast<std::size_t>(size_.width + 7) / 8, static_cast<std::size_t>(size_.height));
}

std::vector<BufferSpec> OutlinesStage::specs(const Blackboard&) const { return {output_.spec(size_)}; }

std::vector<ProgramKey> OutlinesStage::programs() const { return {kPencilProgram}; }

void OutlinesStage::run(StageContext& context) {
  auto kernel = context.kernel(kPencilProgram, "outlines");
  kernel.set_args(context.buffer(buffers::kBoundaries), size_.width, size_.height, strength_, context.buffer(output_));
  context.launch(kernel, static_cast<std::size_t>(size_.width), static_cast<std::size_t>(size_.height));
}

namespace {
// The blurs of the tone run on images reduced by this (a box of factor x factor pixels): a σ-8 Gaussian needs
// no more than a σ-2 one a quarter the size, bilinearly read back, at a sixteenth of the work.
int tone_reduction(float sigma) { return std::max(1, static_cast<int>(sigma / 2.0f)); }
}  // namespace

std::vector<BufferSpec> PencilToneStage::specs(const Blackboard&) const {
  const auto small = ReduceStage::reduced(size_, tone_reduction(options_.sigma));
  return {buffers::kLicToned.spec(size_), scratch::kToneLicBlurred.spec(small), scratch::kToneLumaBlurred.spec(small),
          scratch::kToneScratch.spec(small)};
}

std::vector<ProgramKey> PencilToneStage::programs() const { return {blur_program(), kPencilProgram}; }

void PencilToneStage::run(StageContext& context) {
  const int factor = tone_reduction(options_.sigma);
  const auto small = ReduceStage::reduced(size_, factor);
  // The box of the reduction has variance (factor^2 - 1) / 12 in full-size pixels; the small blur adds the rest.
  const float box_variance = static_cast<float>(factor * factor - 1) / 12.0f;
  const float small_sigma = std::sqrt(std::max(options_.sigma * options_.sigma - box_variance, 0.0f)) / static_cast<float>(factor);
  auto reduce = context.kernel(blur_program(), "reduce_box");
  auto& between = context.buffer(scratch::kToneScratch);
  for (const auto& [source, target] :
       {std::pair<ImageBufferKey, ImageBufferKey>{buffers::kLic, scratch::kToneLicBlurred},
        {buffers::kLuma, scratch::kToneLumaBlurred}}) {
    auto& blurred = context.buffer(target);
    reduce.set_args(context.buffer(source), size_.width, size_.height, 1, factor, small.width, small.height, blurred);
    context.launch(reduce, static_cast<std::size_t>(small.width), static_cast<std::size_t>(small.height));
    gaussian_blur(context, blurred, between, blurred, small, small_sigma, 1);
  }
  auto kernel = context.kernel(kPencilProgram, "follow_tone");
  kernel.set_args(context.buffer(buffers::kLic), context.buffer(scratch::kToneLicBlurred),
                  context.buffer(scratch::kToneLumaBlurred), size_.width, size_.height, factor, small.width,
                  small.height, graphite_, paper_, options_.strength, context.buffer(buffers::kLicToned));
  context.launch(kernel, static_cast<std::size_t>(size_.width), static_cast<std::size_t>(size_.height));
}

std::vector<BufferSpec> PencilLayerStage::specs(const Blackboard&) const { return {buffers::kPencilLayer.spec(size_)}; }

std::vector<ProgramKey> PencilLayerStage::programs() const { return {kPencilProgram}; }

void PencilLayerStage::run(StageContext& context) {
  auto kernel = context.kernel(kPencilProgram, "pencil_layer");
  kernel.set_args(context.buffer(tone_), context.buffer(buffers::kOutlines), static_cast<int>(size_.pixels()),
                  compute::float4_(graphite_[0], graphite_[1], graphite_[2], 1.0f),
                  context.buffer(buffers::kPencilLayer));
  context.launch(kernel, size_.pixels());
}

}  // namespace pastel
