#include "pipeline/stages/segment_stage.hpp"

#include <memory>

#include "pipeline/region_statistics.hpp"
#include "pipeline/stages/stage_util.hpp"

namespace pastel {

namespace {
const ProgramKey kSegmentProgram{"segment.cl", ""};
}  // namespace

namespace scratch = buffers::scratch;

namespace {
// Chunks of the radix sort: enough to keep every core of a CPU or the compute units of a GPU busy,
// few enough that the digit-major histogram (256 x chunks) stays small.
constexpr std::size_t kSortChunks = 256;
constexpr std::size_t kSortChunksPerGroup = 64;

std::size_t edge_count(ImageSize size) { return 4 * size.pixels(); }
}  // namespace

std::vector<BufferSpec> SegmentBlurStage::specs(const Blackboard&) const {
  return {buffers::kSegmentBlurred.spec(size_), scratch::kSegmentBlurScratch.spec(size_)};
}

std::vector<ProgramKey> SegmentBlurStage::programs() const { return {blur_program()}; }

void SegmentBlurStage::run(StageContext& context) {
  // The blur runs on the 0..1 colour; the edge kernel scales differences to 0..255 units.
  gaussian_blur(context, context.buffer(input_), context.buffer(scratch::kSegmentBlurScratch),
                context.buffer(buffers::kSegmentBlurred), size_, options_.sigma, 4);
}

std::vector<BufferSpec> SegmentEdgesStage::specs(const Blackboard&) const {
  return {buffers::kEdgeKeys.spec(edge_count(size_)), buffers::kEdgeIds.spec(edge_count(size_))};
}

std::vector<ProgramKey> SegmentEdgesStage::programs() const { return {kSegmentProgram}; }

void SegmentEdgesStage::run(StageContext& context) {
  auto kernel = context.kernel(kSegmentProgram, "edge_keys");
  kernel.set_args(context.buffer(buffers::kSegmentBlurred), size_.width, size_.height, 255.0f * options_.key_scale,
                  context.buffer(buffers::kEdgeKeys), context.buffer(buffers::kEdgeIds));
  context.launch(kernel, static_cast<std::size_t>(size_.width), static_cast<std::size_t>(size_.height));
}

std::vector<BufferSpec> SegmentSortStage::specs(const Blackboard&) const {
  const std::size_t edges = edge_count(size_);
  return {buffers::kSortedKeys.spec(edges), buffers::kSortedIds.spec(edges), scratch::kSortScratchKeys.spec(edges),
          scratch::kSortScratchIds.spec(edges), scratch::kSortHistogram.spec(256 * kSortChunks)};
}

std::vector<ProgramKey> SegmentSortStage::programs() const { return {kSegmentProgram, scan_program()}; }

void SegmentSortStage::run(StageContext& context) {
  const auto count = static_cast<cl_uint>(edge_count(size_));
  const auto chunk = static_cast<cl_uint>((count + kSortChunks - 1) / kSortChunks);
  auto& histogram = context.buffer(scratch::kSortHistogram);
  auto histogram_kernel = context.kernel(kSegmentProgram, "radix_histogram");
  auto scan_kernel = context.kernel(scan_program(), "exclusive_scan_serial");
  auto scatter_kernel = context.kernel(kSegmentProgram, "radix_scatter");
  // Three passes: edges -> sorted -> scratch -> sorted.
  compute::buffer* keys_in = &context.buffer(buffers::kEdgeKeys);
  compute::buffer* ids_in = &context.buffer(buffers::kEdgeIds);
  compute::buffer* keys_out = &context.buffer(buffers::kSortedKeys);
  compute::buffer* ids_out = &context.buffer(buffers::kSortedIds);
  compute::buffer* keys_spare = &context.buffer(scratch::kSortScratchKeys);
  compute::buffer* ids_spare = &context.buffer(scratch::kSortScratchIds);
  for (cl_uint shift : {0u, 8u, 16u}) {
    histogram_kernel.set_args(*keys_in, count, chunk, static_cast<cl_uint>(kSortChunks), shift, histogram);
    context.launch(histogram_kernel, kSortChunks, 0, kSortChunksPerGroup);
    scan_kernel.set_args(histogram, static_cast<cl_uint>(256 * kSortChunks));
    context.launch(scan_kernel, 1, 0, 1);
    scatter_kernel.set_args(*keys_in, *ids_in, count, chunk, static_cast<cl_uint>(kSortChunks), shift, histogram,
                            *keys_out, *ids_out);
    context.launch(scatter_kernel, kSortChunks, 0, kSortChunksPerGroup);
    keys_in = keys_out;
    ids_in = ids_out;
    std::swap(keys_out, keys_spare);
    std::swap(ids_out, ids_spare);
  }
  // The reads follow the last pass; the union-find stage waits for them.
  auto sorted = std::make_shared<SortedEdges>();
  sorted->keys.resize(count);
  sorted->ids.resize(count);
  for (auto [buffer, host] : {std::pair{keys_in, &sorted->keys}, std::pair{ids_in, &sorted->ids}}) {
    sorted->reads.push_back(context.read_async(*buffer, 0, count * sizeof(std::uint32_t), host->data()));
  }
  context.put(board::kSortedEdges, sorted);
}

std::vector<BufferSpec> SegmentUnionFindStage::specs(const Blackboard&) const { return {labels_.spec(size_)}; }

void SegmentUnionFindStage::run(StageContext& context) {
  const auto sorted = context.get(board::kSortedEdges);
  try {
    for (auto& read : sorted->reads) read.wait();
  } catch (const compute::opencl_error& error) {
    throw_opencl_error(context.stage(), "clWaitForEvents(sorted edges)", error.error_code());
  }
  const auto& keys = sorted->keys;
  const auto& ids = sorted->ids;
  auto labels = std::make_shared<std::vector<std::uint32_t>>();
  std::uint32_t region_count = 0;
  context.host_work(
      [&] { *labels = felzenszwalb_from_sorted_edges(keys, ids, size_.width, size_.height, options_, &region_count); });
  upload(context, labels_, *labels);
  context.put(board::kRegionCount, region_count);
  context.put(labels_ == buffers::kLabels ? board::kLabels : board::kReducedLabels, HostLabels(labels));
}

std::vector<BufferSpec> SegmentExpandStage::specs(const Blackboard&) const { return {buffers::kLabels.spec(size_)}; }

void SegmentExpandStage::run(StageContext& context) {
  const auto& small = *context.get(board::kReducedLabels);
  auto labels = std::make_shared<std::vector<std::uint32_t>>(size_.pixels());
  context.host_work([&] {
    for (int y = 0; y < size_.height; ++y)
      for (int x = 0; x < size_.width; ++x)
        (*labels)[static_cast<std::size_t>(y) * size_.width + x] =
            small[static_cast<std::size_t>(y / factor_) * small_.width + x / factor_];
  });
  upload(context, buffers::kLabels, *labels);
  context.put(board::kLabels, HostLabels(labels));
}

std::vector<BufferSpec> SegmentRegionsStage::specs(const Blackboard& board) const {
  const auto regions = board.get(board::kRegionCount);
  return {buffers::kRegionColor.spec(regions), buffers::kRegionFlow.spec(regions), buffers::kBoundaries.spec(size_)};
}

std::vector<ProgramKey> SegmentRegionsStage::programs() const { return {kSegmentProgram}; }

void SegmentRegionsStage::run(StageContext& context) {
  const float* rgb = host_view<float>(context, buffers::kRgb, 4 * size_.pixels());
  const float* luma = host_view<float>(context, buffers::kLuma, size_.pixels());
  const float* gradient = host_view<float>(context, buffers::kGradient, 2 * size_.pixels());
  // The device draws the boundaries while the host sums the regions.
  auto boundary = context.kernel(kSegmentProgram, "region_boundaries");
  boundary.set_args(context.buffer(buffers::kLabels), size_.width, size_.height, context.buffer(buffers::kBoundaries));
  context.launch(boundary, static_cast<std::size_t>(size_.width), static_cast<std::size_t>(size_.height));

  const auto region_count = context.get(board::kRegionCount);
  const auto& labels = *context.get(board::kLabels);
  auto table = std::make_shared<RegionTable>();
  std::vector<float> color(4 * static_cast<std::size_t>(region_count));
  std::vector<float> flow(4 * static_cast<std::size_t>(region_count));
  context.host_work([&] {
    *table = region_statistics(labels, region_count, size_, rgb, luma, gradient, options_);
    for (std::uint32_t r = 0; r < region_count; ++r) {
      const auto& region = table->regions[r];
      const std::size_t o = 4 * static_cast<std::size_t>(r);
      color[o] = region.mean_rgb[0];
      color[o + 1] = region.mean_rgb[1];
      color[o + 2] = region.mean_rgb[2];
      color[o + 3] = region.mean_luma;
      flow[o] = region.direction[0];
      flow[o + 1] = region.direction[1];
      flow[o + 2] = region.spread;
      flow[o + 3] = region.coherent ? 1.0f : 0.0f;
    }
  });
  upload(context, buffers::kRegionColor, color);
  upload(context, buffers::kRegionFlow, flow);
  context.put(board::kRegions, std::shared_ptr<const RegionTable>(table));
}

}  // namespace pastel
