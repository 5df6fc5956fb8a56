#include "apps/tiff_samples.hpp"

#include <tiffio.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "apps/exif_orientation.hpp"
#include "apps/image_header.hpp"

namespace pastel {

namespace {

struct MemoryFile {
  const std::vector<unsigned char>* bytes;
  toff_t at = 0;
};

tsize_t read_memory(thandle_t handle, tdata_t data, tsize_t size) {
  auto& file = *static_cast<MemoryFile*>(handle);
  const auto total = static_cast<toff_t>(file.bytes->size());
  const auto count = static_cast<toff_t>(std::max<tsize_t>(size, 0));
  const toff_t available = file.at < total ? std::min(count, total - file.at) : 0;
  if (available > 0) std::memcpy(data, file.bytes->data() + file.at, static_cast<std::size_t>(available));
  file.at += available;
  return static_cast<tsize_t>(available);
}
tsize_t write_nothing(thandle_t, tdata_t, tsize_t) { return 0; }
toff_t seek_memory(thandle_t handle, toff_t offset, int whence) {
  auto& file = *static_cast<MemoryFile*>(handle);
  const toff_t base = whence == SEEK_CUR ? file.at : whence == SEEK_END ? static_cast<toff_t>(file.bytes->size()) : 0;
  file.at = base + offset;
  return file.at;
}
int close_nothing(thandle_t) { return 0; }
toff_t memory_size(thandle_t handle) { return static_cast<toff_t>(static_cast<MemoryFile*>(handle)->bytes->size()); }

float half_to_float(std::uint16_t h) {
  const std::uint32_t sign = (h >> 15) & 1u, exponent = (h >> 10) & 0x1fu, mantissa = h & 0x3ffu;
  float magnitude;
  if (exponent == 0) {
    magnitude = std::ldexp(static_cast<float>(mantissa), -24);
  } else if (exponent == 31) {
    magnitude = mantissa == 0 ? std::numeric_limits<float>::infinity() : std::numeric_limits<float>::quiet_NaN();
  } else {
    magnitude = std::ldexp(static_cast<float>(mantissa | 0x400u), static_cast<int>(exponent) - 25);
  }
  return sign ? -magnitude : magnitude;
}

// One sample as a float: unsigned integers over their range, signed ones over their positive range.
float sample_value(const unsigned char* p, int bits, int format) {
  switch (format * 100 + bits) {
    case SAMPLEFORMAT_UINT * 100 + 8: return *p / 255.0f;
    case SAMPLEFORMAT_UINT * 100 + 16: { std::uint16_t v; std::memcpy(&v, p, 2); return v / 65535.0f; }
    case SAMPLEFORMAT_UINT * 100 + 32: { std::uint32_t v; std::memcpy(&v, p, 4); return static_cast<float>(v / 4294967295.0); }
    case SAMPLEFORMAT_UINT * 100 + 64: { std::uint64_t v; std::memcpy(&v, p, 8); return static_cast<float>(static_cast<double>(v) / 18446744073709551615.0); }
    case SAMPLEFORMAT_INT * 100 + 8: return static_cast<std::int8_t>(*p) / 127.0f;
    case SAMPLEFORMAT_INT * 100 + 16: { std::int16_t v; std::memcpy(&v, p, 2); return v / 32767.0f; }
    case SAMPLEFORMAT_INT * 100 + 32: { std::int32_t v; std::memcpy(&v, p, 4); return static_cast<float>(v / 2147483647.0); }
    case SAMPLEFORMAT_INT * 100 + 64: { std::int64_t v; std::memcpy(&v, p, 8); return static_cast<float>(static_cast<double>(v) / 9223372036854775807.0); }
    case SAMPLEFORMAT_IEEEFP * 100 + 16: { std::uint16_t v; std::memcpy(&v, p, 2); return half_to_float(v); }
    case SAMPLEFORMAT_IEEEFP * 100 + 32: { float v; std::memcpy(&v, p, 4); return v; }
    case SAMPLEFORMAT_IEEEFP * 100 + 64: { double v; std::memcpy(&v, p, 8); return static_cast<float>(v); }
    default: return 0.0f;
  }
}

bool readable_layout(int bits, int format) {
  if (format == SAMPLEFORMAT_IEEEFP) return bits == 16 || bits == 32 || bits == 64;
  return (format == SAMPLEFORMAT_UINT || format == SAMPLEFORMAT_INT) && (bits == 8 || bits == 16 || bits == 32 || bits == 64);
}

// Every sample of the first directory into `samples` (height x width x channels, TIFF's channel order).
bool read_samples(TIFF* tiff, std::uint32_t width, std::uint32_t height, int channels, int bits, int format,
                  bool separate, std::vector<float>& samples) {
  const int bytes = bits / 8;
  const int planes = separate ? channels : 1, per_pixel = separate ? 1 : channels;
  std::vector<unsigned char> buffer;
  const auto store = [&](const unsigned char* from, std::uint32_t x0, std::uint32_t y, std::uint32_t count, int plane) {
    for (std::uint32_t i = 0; i < count && x0 + i < width; ++i)
      for (int c = 0; c < per_pixel; ++c)
        samples[(static_cast<std::size_t>(y) * width + x0 + i) * channels + plane + c] =
            sample_value(from + (static_cast<std::size_t>(i) * per_pixel + c) * bytes, bits, format);
  };
  if (TIFFIsTiled(tiff)) {
    std::uint32_t tile_width = 0, tile_height = 0;
    TIFFGetField(tiff, TIFFTAG_TILEWIDTH, &tile_width);
    TIFFGetField(tiff, TIFFTAG_TILELENGTH, &tile_height);
    const tmsize_t tile_bytes = TIFFTileSize(tiff);
    // A tile far larger than the image it covers (a hostile header) is refused before its buffer exists.
    const std::uint64_t most_tile_area = 4 * std::max<std::uint64_t>(static_cast<std::uint64_t>(width) * height, 4096);
    if (tile_width == 0 || tile_height == 0 || tile_bytes <= 0 ||
        static_cast<std::uint64_t>(tile_width) * tile_height > most_tile_area ||
        static_cast<std::uint64_t>(tile_width) * tile_height * per_pixel * bytes > static_cast<std::uint64_t>(tile_bytes))
      return false;
    buffer.resize(static_cast<std::size_t>(tile_bytes));
    for (int plane = 0; plane < planes; ++plane)
      for (std::uint32_t ty = 0; ty < height; ty += tile_height)
        for (std::uint32_t tx = 0; tx < width; tx += tile_width) {
          if (TIFFReadTile(tiff, buffer.data(), tx, ty, 0, static_cast<std::uint16_t>(plane)) < 0) return false;
          for (std::uint32_t row = 0; row < tile_height && ty + row < height; ++row)
            store(buffer.data() + static_cast<std::size_t>(row) * tile_width * per_pixel * bytes, tx, ty + row, tile_width, plane);
        }
    return true;
  }
  const tmsize_t line_bytes = TIFFScanlineSize(tiff);
  if (line_bytes <= 0 || static_cast<std::uint64_t>(width) * per_pixel * bytes > static_cast<std::uint64_t>(line_bytes)) return false;
  buffer.resize(static_cast<std::size_t>(line_bytes));
  for (int plane = 0; plane < planes; ++plane)
    for (std::uint32_t y = 0; y < height; ++y) {
      if (TIFFReadScanline(tiff, buffer.data(), y, static_cast<std::uint16_t>(plane)) < 0) return false;
      store(buffer.data(), 0, y, width, plane);
    }
  return true;
}

// Palette, bilevel, gray under 8 bits, min-is-white, YCbCr, CMYK and the like, as libtiff renders them to
// 8-bit RGBA, turned as the file's orientation says; BGR, or BGRA where the file has more than its colour
// channels. libtiff is asked for the rows as stored (its own turning knows flips, not the transposed 5 to 8).
cv::Mat rgba_image(TIFF* tiff, std::uint32_t width, std::uint32_t height, int channels, int orientation) {
  char message[1024];
  if (!TIFFRGBAImageOK(tiff, message)) return {};
  std::vector<std::uint32_t> raster(static_cast<std::size_t>(width) * height);
  if (!TIFFReadRGBAImageOriented(tiff, width, height, raster.data(), orientation, 0)) return {};
  std::uint16_t extra = 0, *kinds = nullptr;
  TIFFGetFieldDefaulted(tiff, TIFFTAG_EXTRASAMPLES, &extra, &kinds);
  const bool alpha = extra > 0 && channels > 1;
  cv::Mat mat(static_cast<int>(height), static_cast<int>(width), alpha ? CV_8UC4 : CV_8UC3);
  for (std::uint32_t y = 0; y < height; ++y)
    for (std::uint32_t x = 0; x < width; ++x) {
      const std::uint32_t p = raster[static_cast<std::size_t>(y) * width + x];
      unsigned char* out = mat.ptr<unsigned char>(static_cast<int>(y)) + static_cast<std::size_t>(x) * mat.channels();
      out[0] = static_cast<unsigned char>(TIFFGetB(p));
      out[1] = static_cast<unsigned char>(TIFFGetG(p));
      out[2] = static_cast<unsigned char>(TIFFGetR(p));
      if (alpha) out[3] = static_cast<unsigned char>(TIFFGetA(p));
    }
  apply_exif_orientation(mat, orientation);
  return mat;
}

}  // namespace

cv::Mat decode_tiff(const std::vector<unsigned char>& bytes) {
  if (!is_tiff(bytes)) return {};
  // libtiff's complaints go to its handlers; the caller says what failed in one line of its own.
  const TIFFErrorHandler errors = TIFFSetErrorHandler(nullptr), warnings = TIFFSetWarningHandler(nullptr);
  MemoryFile file{&bytes};
  TIFF* tiff = TIFFClientOpen("memory", "rm", &file, read_memory, write_nothing, seek_memory, close_nothing, memory_size,
                              nullptr, nullptr);
  cv::Mat mat;
  if (tiff) {
    std::uint32_t width = 0, height = 0;
    std::uint16_t channels = 1, bits = 1, format = SAMPLEFORMAT_UINT, planar = PLANARCONFIG_CONTIG, orientation = 1;
    TIFFGetField(tiff, TIFFTAG_IMAGEWIDTH, &width);
    TIFFGetField(tiff, TIFFTAG_IMAGELENGTH, &height);
    TIFFGetFieldDefaulted(tiff, TIFFTAG_SAMPLESPERPIXEL, &channels);
    TIFFGetFieldDefaulted(tiff, TIFFTAG_BITSPERSAMPLE, &bits);
    TIFFGetFieldDefaulted(tiff, TIFFTAG_SAMPLEFORMAT, &format);
    TIFFGetFieldDefaulted(tiff, TIFFTAG_PLANARCONFIG, &planar);
    TIFFGetFieldDefaulted(tiff, TIFFTAG_ORIENTATION, &orientation);
    if (orientation < 1 || orientation > 8) orientation = 1;  // an unknown value: as stored
    std::uint16_t photometric = PHOTOMETRIC_MINISBLACK;
    TIFFGetFieldDefaulted(tiff, TIFFTAG_PHOTOMETRIC, &photometric);
    const bool sized = width > 0 && height > 0 && width <= (1u << 30) / std::max<std::uint32_t>(height, 1);
    const bool samples_as_stored =
        ((photometric == PHOTOMETRIC_MINISBLACK && channels <= 2) || (photometric == PHOTOMETRIC_RGB && channels >= 3)) &&
        channels <= 4 && readable_layout(bits, format);
    std::uint16_t extra = 0, *kinds = nullptr;
    TIFFGetFieldDefaulted(tiff, TIFFTAG_EXTRASAMPLES, &extra, &kinds);
    const bool premultiplied = extra > 0 && kinds && kinds[0] == EXTRASAMPLE_ASSOCALPHA;
    std::vector<float> samples;
    if (sized && !samples_as_stored) {
      mat = rgba_image(tiff, width, height, channels, orientation);
    } else if (sized) {
      samples.assign(static_cast<std::size_t>(width) * height * channels, 0.0f);
      if (read_samples(tiff, width, height, channels, bits, format, planar == PLANARCONFIG_SEPARATE, samples)) {
        // Associated alpha: the colour was stored multiplied by it; the pipeline takes it straight, as PNG's.
        if (premultiplied && (channels == 2 || channels == 4)) {
          for (std::size_t p = 0; p < samples.size(); p += static_cast<std::size_t>(channels)) {
            const float alpha = samples[p + static_cast<std::size_t>(channels) - 1];
            for (int c = 0; c + 1 < channels; ++c) samples[p + static_cast<std::size_t>(c)] = alpha > 0.0f ? samples[p + static_cast<std::size_t>(c)] / alpha : 0.0f;
          }
        }
        cv::Mat stored(static_cast<int>(height), static_cast<int>(width), CV_32FC(channels), samples.data());
        if (channels == 2) {  // gray and alpha
          cv::Mat parts[2];
          cv::split(stored, parts);
          cv::merge(std::vector<cv::Mat>{parts[0], parts[0], parts[0], parts[1]}, mat);
        } else if (channels >= 3) {
          cv::cvtColor(stored, mat, channels == 3 ? cv::COLOR_RGB2BGR : cv::COLOR_RGBA2BGRA);
        } else {
          mat = stored.clone();
        }
        apply_exif_orientation(mat, orientation);
      }
    }
    TIFFClose(tiff);
  }
  TIFFSetErrorHandler(errors);
  TIFFSetWarningHandler(warnings);
  return mat;
}

}  // namespace pastel
