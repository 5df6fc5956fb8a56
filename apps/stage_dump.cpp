#include "apps/stage_dump.hpp"

#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "apps/codecs.hpp"
#include "host/error.hpp"
#include "pipeline/buffer_keys.hpp"

namespace pastel {

namespace {

void write(OutputFiles& outputs, const std::string& path, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  if (!encode_image_file(".png", image, bytes)) throw Error("could not encode stage dump '" + path + "'");
  outputs.add(path, "stage dump", std::move(bytes), true);
}

cv::Mat rgba_to_bgr8(const float* rgba, int width, int height) {
  cv::Mat rgba_mat(height, width, CV_32FC4, const_cast<float*>(rgba));
  cv::Mat bgr;
  cv::cvtColor(rgba_mat, bgr, cv::COLOR_RGBA2BGR);
  bgr.convertTo(bgr, CV_8UC3, 255.0);
  return bgr;
}

}  // namespace

void dump_stages(Executor& executor, const std::string& folder, OutputFiles& outputs) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (fs::exists(folder, error) && !fs::is_directory(folder, error)) {
    throw Error("stage dump folder '" + folder + "' is a file");
  }
  for (const auto& spec : executor.retained()) {
    if (spec.view == View::None) continue;
    const int w = spec.width;
    const int h = spec.height;
    const std::size_t pixels = static_cast<std::size_t>(w) * h;
    const fs::path base = fs::path(folder) / spec.name;
    switch (spec.view) {
      case View::Gray: {
        auto values = executor.read<float>(spec.name, pixels);
        cv::Mat gray(h, w, CV_32F, values.data());
        cv::Mat out;
        gray.convertTo(out, CV_8U, 255.0);
        write(outputs, base.string() + ".png", out);
        break;
      }
      case View::Rgba: {
        auto values = executor.read<float>(spec.name, 4 * pixels);
        write(outputs, base.string() + ".png", rgba_to_bgr8(values.data(), w, h));
        break;
      }
      case View::Flow: {
        auto values = executor.read<float>(spec.name, 2 * pixels);
        cv::Mat hsv(h, w, CV_8UC3);
        for (std::size_t i = 0; i < pixels; ++i) {
          const float x = values[2 * i];
          const float y = values[2 * i + 1];
          const float length = std::hypot(x, y);
          // A stroke direction has no sign: the doubled angle maps d and -d to one hue.
          const double doubled = std::atan2(2.0 * x * y, x * x - y * y);
          const double hue = (doubled + M_PI) / (2.0 * M_PI) * 180.0;
          hsv.at<cv::Vec3b>(static_cast<int>(i / w), static_cast<int>(i % w)) =
              cv::Vec3b(static_cast<uchar>(std::min(179.0, hue)), 200, static_cast<uchar>(length > 0.5f ? 255 : 0));
        }
        cv::Mat bgr;
        cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
        write(outputs, base.string() + ".png", bgr);
        break;
      }
      case View::Labels: {
        cv::Mat out(h, w, CV_16U);
        if (spec.bytes == pixels * 4) {
          const auto values = executor.read<std::uint32_t>(spec.name, pixels);
          for (std::size_t i = 0; i < pixels; ++i) out.at<std::uint16_t>(static_cast<int>(i / w), static_cast<int>(i % w)) = static_cast<std::uint16_t>(std::min<std::uint32_t>(values[i], 65535));
        } else {
          const auto values = executor.read<unsigned char>(spec.name, pixels);
          for (std::size_t i = 0; i < pixels; ++i) out.at<std::uint16_t>(static_cast<int>(i / w), static_cast<int>(i % w)) = values[i];
        }
        write(outputs, base.string() + ".png", out);
        break;
      }
      case View::Mask: {
        auto values = executor.read<unsigned char>(spec.name, pixels);
        cv::Mat mask(h, w, CV_8U, values.data());
        write(outputs, base.string() + ".png", mask * 255);
        break;
      }
      case View::Layers: {
        auto values = executor.read<float>(spec.name, 4 * pixels * static_cast<std::size_t>(spec.planes));
        for (int layer = 0; layer < spec.planes; ++layer) {
          const float* plane = values.data() + 4 * pixels * static_cast<std::size_t>(layer);
          cv::Mat density(h, w, CV_8U);
          std::vector<float> color(4 * pixels);
          for (std::size_t i = 0; i < pixels; ++i) {
            const float d = plane[4 * i + 3];
            density.at<uchar>(static_cast<int>(i / w), static_cast<int>(i % w)) =
                static_cast<uchar>(std::lround(255.0f * std::min(1.0f, std::max(0.0f, d))));
            // Premultiplied noise is shown unpremultiplied, so both dumps read as colours.
            const float scale = spec.name == buffers::kNoise.name ? (d > 0.0f ? 1.0f / d : 0.0f) : 1.0f;
            for (int c = 0; c < 3; ++c) color[4 * i + c] = std::min(1.0f, plane[4 * i + c] * scale);
            color[4 * i + 3] = 1.0f;
          }
          const std::string prefix = base.string() + "-" + std::to_string(layer);
          write(outputs, prefix + "-density.png", density);
          write(outputs, prefix + "-color.png", rgba_to_bgr8(color.data(), w, h));
        }
        break;
      }
      case View::None:
        break;
    }
  }
}

}  // namespace pastel
