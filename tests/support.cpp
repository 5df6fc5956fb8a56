#include "tests/support.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace pastel::test {

Runtime& runtime() {
  static std::unique_ptr<Runtime> shared;
  if (!shared) {
    const char* spec = std::getenv("PASTEL_TEST_DEVICE");
    shared = std::make_unique<Runtime>(std::string(spec ? spec : ""));
  }
  return *shared;
}

namespace {
std::uint32_t fresh_seed() {
  if (const char* pinned = std::getenv("PASTEL_TEST_SEED")) return static_cast<std::uint32_t>(std::strtoul(pinned, nullptr, 10));
  return std::random_device{}();
}
}  // namespace

Fresh::Fresh()
    : seed_(fresh_seed()),
      engine_(seed_),
      trace_(__FILE__, __LINE__, "random inputs from PASTEL_TEST_SEED=" + std::to_string(seed_)) {}

std::vector<float> Fresh::floats(std::size_t n, float lo, float hi) {
  std::vector<float> values(n);
  for (auto& v : values) v = uniform(lo, hi);
  return values;
}

std::vector<BufferSpec> HostBuffers::specs(const Blackboard&) const {
  std::vector<BufferSpec> specs;
  for (const auto& entry : buffers_) specs.push_back({entry.name, entry.bytes.size()});
  return specs;
}

void HostBuffers::run(StageContext& context) {
  for (const auto& entry : buffers_) {
    if (entry.bytes.empty()) continue;
    context.write(context.buffer(entry.name), 0, entry.bytes.size(), entry.bytes.data());
  }
  for (const auto& put : board_values_) put(context);
}

std::set<std::string> program_names(const std::vector<ProgramKey>& programs) {
  std::set<std::string> names;
  for (const auto& program : programs) names.insert(program.file + " " + program.options);
  return names;
}

Executor run_all(Graph& graph) {
  Executor executor(runtime());
  executor.keep_everything(true);
  executor.run(graph);
  return executor;
}

std::shared_ptr<RawImage> painted_photo(ImageSize size, const std::function<std::array<double, 3>(int, int)>& bgr) {
  auto image = std::make_shared<RawImage>();
  image->size = size;
  image->channels = 3;
  image->bytes_per_sample = 1;
  image->samples.resize(3 * size.pixels());
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const auto color = bgr(x, y);
      for (int c = 0; c < 3; ++c) {
        image->samples[3 * (static_cast<std::size_t>(y) * size.width + x) + c] =
            static_cast<unsigned char>(std::lround(255.0 * std::clamp(color[c], 0.0, 1.0)));
      }
    }
  }
  return image;
}

RawImage sample_photo(int width) {
  const cv::Mat source = cv::imread(std::string(PASTEL_EXAMPLES) + "/coffee.png", cv::IMREAD_COLOR);
  const int height = static_cast<int>(std::lround(static_cast<double>(source.rows) * width / source.cols));
  cv::Mat resized;
  cv::resize(source, resized, cv::Size(width, height), 0, 0, cv::INTER_AREA);
  RawImage image;  // channels in OpenCV's order, as load_image gives them
  image.size = {width, height};
  image.channels = 3;
  image.bytes_per_sample = 1;
  image.samples.assign(resized.datastart, resized.dataend);
  return image;
}

std::vector<unsigned char> with_png_chunk(std::vector<unsigned char> png, const char* type,
                                          const std::vector<unsigned char>& data) {
  std::vector<unsigned char> chunk;
  const auto put_be = [&](std::uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) chunk.push_back(static_cast<unsigned char>(v >> shift));
  };
  put_be(static_cast<std::uint32_t>(data.size()));
  chunk.insert(chunk.end(), type, type + 4);
  chunk.insert(chunk.end(), data.begin(), data.end());
  put_be(static_cast<std::uint32_t>(crc32(0L, chunk.data() + 4, static_cast<uInt>(chunk.size() - 4))));
  png.insert(png.begin() + 8 + 25, chunk.begin(), chunk.end());  // the signature, then IHDR's 25 bytes
  return png;
}

}  // namespace pastel::test
