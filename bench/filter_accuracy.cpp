// The fast thick filter against the exact one: for each photo (resized to --width) and each preset, the
// mean and 99th-percentile absolute difference per channel of the filtered layers (premultiplied colour and
// density) and of the composited picture, worst channel shown, in 1/255 units; the same for the exact filter
// against itself on a lattice shifted by 1/3 pixel (the rounding floor); and both filters' times.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "bench/raw_image.hpp"
#include "host/error.hpp"
#include "pipeline/filter_accuracy.hpp"

namespace {

using namespace pastel;

std::shared_ptr<const RawImage> load_resized(const std::string& path, int width) {
  const cv::Mat source = cv::imread(path, cv::IMREAD_COLOR);
  if (source.empty()) throw Error("cannot read image '" + path + "'");
  const int height = std::max(1, static_cast<int>(std::lround(static_cast<double>(source.rows) * width / source.cols)));
  cv::Mat mat;
  cv::resize(source, mat, cv::Size(width, height), 0, 0, cv::INTER_AREA);
  return bench::raw_image(mat);
}

ChannelError worst(const std::vector<ChannelError>& errors) {
  ChannelError result;
  for (const auto& e : errors) {
    result.mean = std::max(result.mean, e.mean);
    result.p99 = std::max(result.p99, e.p99);
  }
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Fast thick filter accuracy against the exact filter"};
  std::vector<std::string> images;
  std::vector<std::string> preset_names;
  int width = 320;
  std::string device;
  StyleOptions options;
  app.add_option("images", images, "photos")->required();
  app.add_option("--width", width, "resize each photo to this width")->check(CLI::Range(16, 4096));
  app.add_option("--presets", preset_names, "presets (default: all)");
  app.add_option("--orientations", options.filter.orientations, "fast filter directions");
  app.add_option("--bins", options.filter.intensity_bins, "fast filter intensity levels");
  app.add_option("--device", device, "OpenCL device");
  CLI11_PARSE(app, argc, argv);
  try {
    if (preset_names.empty()) {
      for (const auto& preset : presets()) preset_names.push_back(preset.name);
    }
    Runtime runtime(device);
    std::printf("| photo | preset | exact ms | fast ms | layers mean | layers p99 | picture mean | picture p99 |"
                " floor: picture mean | picture p99 |\n");
    std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (const auto& path : images) {
      const auto image = load_resized(path, width);
      const std::string name = path.substr(path.find_last_of('/') + 1);
      for (const auto& preset : preset_names) {
        options.region_strokes = {find_preset(preset).stroke};
        const FilterAccuracy accuracy = compare_filters(runtime, image, options, true);
        const ChannelError layers = worst(accuracy.filtered), picture = worst(accuracy.picture);
        const ChannelError floor = worst(accuracy.floor_picture);
        std::printf("| %s %dx%d | %s | %.0f | %.0f | %.3f | %.2f | %.3f | %.2f | %.3f | %.2f |\n", name.c_str(),
                    image->size.width, image->size.height, preset.c_str(), accuracy.exact_ms, accuracy.fast_ms,
                    layers.mean, layers.p99, picture.mean, picture.p99, floor.mean, floor.p99);
        std::fflush(stdout);
      }
    }
  } catch (const std::exception& error) {
    std::cerr << "error: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
