#include "apps/image_io.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "apps/image_header.hpp"
#include "host/error.hpp"
#include "host/quiet_stderr.hpp"
#include "host/regular_file.hpp"

namespace pastel {
namespace fs = std::filesystem;

RawImage load_image(const std::string& path) {
  require_regular_file(path, "input");
  if (!std::ifstream(path, std::ios::binary).good()) throw Error("input '" + path + "' cannot be read");
  cv::Mat mat;
  std::string messages;
  try {
    const QuietStderr quiet;
    // A JPEG (no alpha to keep) is read as its EXIF orientation says, as viewers show it: a portrait phone
    // photo stands upright; IMREAD_UNCHANGED would ignore the orientation.
    const int flags = cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR | (is_jpeg(path) ? 0 : cv::IMREAD_UNCHANGED);
    mat = cv::imread(path, flags);
    messages = quiet.text();
  } catch (const cv::Exception&) {
    mat.release();
  }
  if (mat.empty()) throw Error("input '" + path + "' is not an image OpenCV can decode (or it is empty)");
  // libjpeg decodes a file cut short or with corrupt data all the same, filling the rest with grey, and
  // says so only on standard error.
  for (const char* damage : {"Premature end of JPEG file", "Corrupt JPEG data"}) {
    if (messages.find(damage) != std::string::npos) {
      throw Error("input '" + path + "' is a damaged JPEG (" + damage + "); it would render with grey patches");
    }
  }
  if ((mat.depth() == CV_32F || mat.depth() == CV_64F) && !cv::checkRange(mat)) {
    throw Error("input '" + path + "' has NaN or infinite samples");
  }
  if (mat.depth() == CV_8S || mat.depth() == CV_16S || mat.depth() == CV_32S || mat.depth() == CV_64F) {
    mat.convertTo(mat, CV_32F, mat.depth() == CV_64F ? 1.0 : 1.0 / 65535.0);
  }
  if (mat.channels() == 2) throw Error("input '" + path + "' has 2 channels (gray, RGB or RGBA expected)");
  RawImage image;
  image.size = {mat.cols, mat.rows};
  image.channels = mat.channels();
  image.bytes_per_sample = static_cast<int>(mat.elemSize1());
  const cv::Mat continuous = mat.isContinuous() ? mat : mat.clone();
  image.samples.assign(continuous.datastart, continuous.dataend);
  validate(image);
  return image;
}

void check_image_type(const std::string& output) {
  // Encoding a pixel finds, before the render, what would only fail after it: no extension at all (".png" is a
  // name without one), or a type this OpenCV build knows but will not write (OpenEXR, disabled by default).
  const auto extension = lowercase_extension(output);
  bool encodes = false;
  try {
    const QuietStderr quiet;
    std::vector<unsigned char> bytes;
    encodes = !extension.empty() && cv::haveImageWriter(output) && cv::imencode(extension, cv::Mat(1, 1, CV_8UC3, cv::Scalar::all(0)), bytes);
  } catch (const cv::Exception&) {
    encodes = false;
  }
  if (!encodes) throw Error("output '" + output + "': not an image type this tool writes (use .png, .jpg or .tif)");
}

std::string lowercase_extension(const std::string& path) {
  auto extension = fs::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

std::vector<unsigned char> encode_image(const std::string& path, const FloatImage& image) {
  const auto extension = lowercase_extension(path);
  const bool sixteen = extension == ".tif" || extension == ".tiff";
  const int depth = sixteen ? CV_16U : CV_8U;
  const double scale = sixteen ? 65535.0 : 255.0;
  cv::Mat rgb(image.size.height, image.size.width, CV_32FC(image.channels), const_cast<float*>(image.data.data()));
  cv::Mat out;
  rgb.convertTo(out, CV_MAKETYPE(depth, image.channels), scale);
  if (image.channels == 3) cv::cvtColor(out, out, cv::COLOR_RGB2BGR);
  std::vector<unsigned char> bytes;
  bool encoded = false;
  try {
    encoded = cv::imencode(extension, out, bytes);
  } catch (const cv::Exception&) {
    encoded = false;
  }
  if (!encoded) throw Error("could not encode '" + path + "' as " + extension);
  return bytes;
}

}  // namespace pastel
