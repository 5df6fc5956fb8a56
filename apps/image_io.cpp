#include "apps/image_io.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "apps/codecs.hpp"
#include "apps/exif_orientation.hpp"
#include "apps/image_header.hpp"
#include "apps/tiff_samples.hpp"
#include "host/error.hpp"
#include "host/quiet_stderr.hpp"
#include "host/regular_file.hpp"

namespace pastel {
namespace fs = std::filesystem;


RawImage decode_image(const std::vector<unsigned char>& bytes, const std::string& name, std::size_t max_pixels) {
  const std::string input = "input '" + name + "'";
  if (bytes.empty()) throw Error(input + " is empty, not an image");
  const auto declared = declared_image_size(bytes);
  if (!declared) {
    throw Error(input + " is not an image this tool reads (" + std::string(kReadableFormats) +
                "), or its header is damaged");
  }
  if (declared->pixels() > max_pixels) {
    throw Error(input + " declares " + std::to_string(declared->width) + "x" + std::to_string(declared->height) +
                " pixels, more than the " + std::to_string(max_pixels) + " this run may decode");
  }
  if (is_jpeg(bytes) && !jpeg_reaches_its_end(bytes)) {
    throw Error(input + " is a damaged JPEG (Premature end of JPEG file); it would render with grey patches");
  }
  // OpenCV takes the first decoder whose signature the bytes carry, whatever the header says they are, and
  // its DICOM reader (GDCM: "DICM" at byte 128) aborts the process on a damaged file; the tool reads no DICOM.
  if (bytes.size() >= 132 && std::equal(bytes.begin() + 128, bytes.begin() + 132, "DICM")) {
    throw Error(input + " carries a DICOM signature (DICM at byte 128), which this tool does not read");
  }
  cv::Mat mat;
  std::string messages;
  try {
    const QuietStderr quiet;
    if (is_tiff(bytes)) {
      mat = decode_tiff(bytes);
    } else {
      // A JPEG (no alpha to keep) is read as its EXIF orientation says, as viewers show it: a portrait phone
      // photo stands upright; IMREAD_UNCHANGED would ignore the orientation. PNGs and WebPs (alpha kept) are
      // turned here.
      const int flags = cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR | (is_jpeg(bytes) ? 0 : cv::IMREAD_UNCHANGED);
      mat = decode_image_file(bytes, flags);
      if (!mat.empty()) apply_exif_orientation(mat, png_or_webp_exif_orientation(bytes));
    }
    messages = quiet.text();
  } catch (const cv::Exception&) {
    mat.release();
  }
  if (mat.empty()) throw Error(input + " is not an image the decoders can read (damaged, cut short, or a variant of its format they do not support)");
  // libjpeg decodes corrupt data all the same, filling the rest with grey, and says so only on standard error.
  for (const char* damage : {"Premature end of JPEG file", "Corrupt JPEG data"}) {
    if (messages.find(damage) != std::string::npos) {
      throw Error(input + " is a damaged JPEG (" + damage + "); it would render with grey patches");
    }
  }
  // An EXIF orientation may turn the picture a quarter: the same two sides either way.
  const bool as_declared = (mat.cols == declared->width && mat.rows == declared->height) ||
                           (mat.cols == declared->height && mat.rows == declared->width);
  if (!as_declared) {
    throw Error(input + " declares " + std::to_string(declared->width) + "x" + std::to_string(declared->height) +
                " pixels but decodes to " + std::to_string(mat.cols) + "x" + std::to_string(mat.rows));
  }
  if ((mat.depth() == CV_32F || mat.depth() == CV_64F) && !cv::checkRange(mat)) {
    throw Error(input + " has NaN or infinite samples");
  }
  // Signed integers (a 32-bit TIFF, say) span their type's positive range, as unsigned ones do theirs; the
  // load stage clamps negative samples to black.
  const double full_range = mat.depth() == CV_8S ? 127.0 : mat.depth() == CV_16S ? 32767.0 : mat.depth() == CV_32S ? 2147483647.0 : 1.0;
  if (mat.depth() == CV_8S || mat.depth() == CV_16S || mat.depth() == CV_32S || mat.depth() == CV_64F) {
    mat.convertTo(mat, CV_32F, 1.0 / full_range);
  }
  if (mat.channels() == 2) throw Error(input + " has 2 channels (gray, RGB or RGBA expected)");
  RawImage image;
  image.size = {mat.cols, mat.rows};
  image.channels = mat.channels();
  image.bytes_per_sample = static_cast<int>(mat.elemSize1());
  const cv::Mat continuous = mat.isContinuous() ? mat : mat.clone();
  image.samples.assign(continuous.datastart, continuous.dataend);
  validate(image);
  return image;
}

RawImage load_image(const std::string& path, std::size_t max_pixels) {
  require_regular_file(path, "input");
  return decode_image(read_file_bytes(path, "input"), path, max_pixels);
}

void check_image_type(const std::string& output) {
  // Encoding a pixel finds, before the render, what would only fail after it: no extension at all (".png" is a
  // name without one), or a type this OpenCV build knows but will not write (OpenEXR, disabled by default).
  const auto extension = lowercase_extension(output);
  bool encodes = false;
  try {
    const QuietStderr quiet;
    std::vector<unsigned char> bytes;
    encodes = !extension.empty() && can_write_image_file(extension) &&
              encode_image_file(extension, cv::Mat(1, 1, CV_8UC3, cv::Scalar::all(0)), bytes);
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
    encoded = encode_image_file(extension, out, bytes);
  } catch (const cv::Exception&) {
    encoded = false;
  }
  if (!encoded) throw Error("could not encode '" + path + "' as " + extension);
  return bytes;
}

}  // namespace pastel
