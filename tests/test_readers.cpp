// The readers of what a user hands the tool, from memory as the fuzzing targets call them: images (their
// size checked from the header before decoding, integer samples scaled by their type's range, damaged JPEGs
// refused), the region presets JSON and the region map.
#include <tiffio.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "apps/image_header.hpp"
#include "apps/image_io.hpp"
#include "apps/region_map.hpp"
#include "host/error.hpp"
#include "tests/support.hpp"

namespace pastel::test {
namespace {

constexpr std::size_t kAnyPixels = std::size_t{1} << 30;

void expect_error(const std::function<void()>& call, const std::string& reason) {
  try {
    call();
    ADD_FAILURE() << "accepted; expected: " << reason;
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find(reason), std::string::npos) << error.what();
  }
}

// A little-endian TIFF of one row of signed 32-bit gray samples, uncompressed, in one strip.
std::vector<unsigned char> int32_tiff(const std::vector<std::int32_t>& samples) {
  std::vector<unsigned char> tiff{'I', 'I', 42, 0, 8, 0, 0, 0};
  const auto put = [&](std::uint32_t value, int bytes) {
    for (int i = 0; i < bytes; ++i) tiff.push_back(static_cast<unsigned char>(value >> (8 * i)));
  };
  const std::uint32_t entries = 10, data = 8 + 2 + 12 * entries + 4;
  const auto width = static_cast<std::uint32_t>(samples.size());
  put(entries, 2);
  const std::uint32_t tags[10][3] = {{256, 4, width}, {257, 4, 1},     {258, 3, 32},        {259, 3, 1},
                                     {262, 3, 1},     {273, 4, data},  {277, 3, 1},         {278, 4, 1},
                                     {279, 4, 4 * width}, {339, 3, 2}};  // SampleFormat 2: signed integer
  for (const auto& tag : tags) {
    put(tag[0], 2);
    put(tag[1], 2);
    put(1, 4);
    put(tag[2], tag[1] == 3 ? 2 : 4);
    if (tag[1] == 3) put(0, 2);
  }
  put(0, 4);  // no next directory
  for (const auto sample : samples) put(static_cast<std::uint32_t>(sample), 4);
  return tiff;
}

TEST(DecodeImage, ScalesSigned32BitSamplesByTheirFullRange) {
  Fresh fresh;
  std::vector<std::int32_t> samples{0, 1 << 30, 2147483647, -5};
  for (int i = 0; i < 12; ++i) samples.push_back(fresh.integer(0, 2147483647));
  const auto image = decode_image(int32_tiff(samples), "int32.tif", kAnyPixels);
  ASSERT_EQ(image.channels, 1);
  ASSERT_EQ(image.bytes_per_sample, 4);
  ASSERT_EQ(image.size.width, static_cast<int>(samples.size()));
  const auto* got = reinterpret_cast<const float*>(image.samples.data());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    EXPECT_NEAR(got[i], samples[i] / 2147483647.0, 1e-6) << "sample " << i;  // 1.0 was 32768 x too bright
  }
}

// `png` with an eXIf chunk after IHDR whose IFD0 holds only the orientation, in either byte order.
std::vector<unsigned char> with_exif_orientation(std::vector<unsigned char> png, int orientation, bool little) {
  std::vector<unsigned char> exif = little ? std::vector<unsigned char>{'I', 'I', 42, 0, 8, 0, 0, 0, 1, 0, 0x12, 0x01, 3, 0, 1, 0, 0, 0}
                                           : std::vector<unsigned char>{'M', 'M', 0, 42, 0, 0, 0, 8, 0, 1, 0x01, 0x12, 0, 3, 0, 0, 0, 1};
  const auto value = static_cast<unsigned char>(orientation);
  const std::vector<unsigned char> tail = little ? std::vector<unsigned char>{value, 0, 0, 0, 0, 0, 0, 0}
                                                 : std::vector<unsigned char>{0, value, 0, 0, 0, 0, 0, 0};
  exif.insert(exif.end(), tail.begin(), tail.end());
  return with_png_chunk(std::move(png), "eXIf", exif);
}

// OpenCV decodes PNGs as stored; the tool turns them as their EXIF orientation says, each of the eight
// against the mapping the EXIF specification gives (stored pixel for each pixel as seen).
TEST(DecodeImage, TurnsPngsAsTheirExifOrientationSays) {
  Fresh fresh;
  const int w = fresh.integer(2, 9), h = fresh.integer(2, 9);
  cv::Mat stored(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) stored.at<cv::Vec3b>(y, x)[c] = static_cast<uchar>(fresh.integer(0, 255));
  std::vector<unsigned char> png;
  ASSERT_TRUE(cv::imencode(".png", stored, png));
  for (int orientation = 1; orientation <= 8; ++orientation) {
    const auto image = decode_image(with_exif_orientation(png, orientation, fresh.integer(0, 1) == 1), "exif.png", kAnyPixels);
    const bool turned = orientation >= 5;
    ASSERT_EQ(image.size.width, turned ? h : w) << orientation;
    ASSERT_EQ(image.size.height, turned ? w : h) << orientation;
    for (int y = 0; y < image.size.height; ++y)
      for (int x = 0; x < image.size.width; ++x) {
        const std::pair<int, int> from[9] = {{0, 0},          {x, y},          {w - 1 - x, y}, {w - 1 - x, h - 1 - y}, {x, h - 1 - y},
                                             {y, x},          {y, h - 1 - x},  {w - 1 - y, h - 1 - x}, {w - 1 - y, x}};
        const auto [sx, sy] = from[orientation];
        for (int c = 0; c < 3; ++c) {
          ASSERT_EQ(image.samples[(static_cast<std::size_t>(y) * image.size.width + x) * 3 + c], stored.at<cv::Vec3b>(sy, sx)[c])
              << "orientation " << orientation << " at " << x << "," << y;
        }
      }
  }
}

// A file's bytes, the file then removed.
std::vector<unsigned char> take_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::vector<unsigned char> contents((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::filesystem::remove(file);
  return contents;
}

// A TIFF layout OpenCV's decoder refuses and libtiff reads.
struct TiffLayout {
  int channels, bits, format;
  bool tiled, separate;
};

float to_half_and_back(float value, std::uint16_t& half) {
  // Values in [0, 1] as halves: 10 mantissa bits below the leading one, from exponent -14 up.
  if (value < 6.1035e-5f) {
    half = static_cast<std::uint16_t>(std::lround(value * 16777216.0f));
    return half / 16777216.0f;
  }
  const int exponent = static_cast<int>(std::floor(std::log2(value)));
  auto mantissa = static_cast<int>(std::lround((value / std::ldexp(1.0f, exponent) - 1.0f) * 1024.0f));
  int e = exponent;
  if (mantissa == 1024) mantissa = 0, ++e;
  half = static_cast<std::uint16_t>(((e + 15) << 10) | mantissa);
  return std::ldexp(1.0f + mantissa / 1024.0f, e);
}

// Writes `values` (height x width x channels in [0, 1], TIFF's channel order) as `layout`; returns the file's
// bytes and, in `expected`, each sample as the layout holds it, over its type's positive range.
std::vector<unsigned char> layout_tiff(const TiffLayout& layout, int width, int height, const std::vector<float>& values,
                                       std::vector<float>& expected) {
  const auto file = std::filesystem::temp_directory_path() / ("pastel-layout-" + std::to_string(::getpid()) + ".tif");
  TIFF* tiff = TIFFOpen(file.c_str(), "w");
  TIFFSetField(tiff, TIFFTAG_IMAGEWIDTH, width);
  TIFFSetField(tiff, TIFFTAG_IMAGELENGTH, height);
  TIFFSetField(tiff, TIFFTAG_SAMPLESPERPIXEL, layout.channels);
  TIFFSetField(tiff, TIFFTAG_BITSPERSAMPLE, layout.bits);
  TIFFSetField(tiff, TIFFTAG_SAMPLEFORMAT, layout.format);
  TIFFSetField(tiff, TIFFTAG_PLANARCONFIG, layout.separate ? PLANARCONFIG_SEPARATE : PLANARCONFIG_CONTIG);
  TIFFSetField(tiff, TIFFTAG_PHOTOMETRIC, layout.channels >= 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK);
  if (layout.channels == 2 || layout.channels == 4) {
    const std::uint16_t extra = EXTRASAMPLE_UNASSALPHA;
    TIFFSetField(tiff, TIFFTAG_EXTRASAMPLES, 1, &extra);
  }
  TIFFSetField(tiff, TIFFTAG_COMPRESSION, layout.tiled ? COMPRESSION_ADOBE_DEFLATE : COMPRESSION_NONE);
  if (layout.tiled) {
    TIFFSetField(tiff, TIFFTAG_TILEWIDTH, 16);
    TIFFSetField(tiff, TIFFTAG_TILELENGTH, 16);
  } else {
    TIFFSetField(tiff, TIFFTAG_ROWSPERSTRIP, 3);
  }
  const int bytes = layout.bits / 8;
  expected.assign(values.size(), 0.0f);
  // The whole image per plane, packed as the layout stores it, then cut into tiles or rows.
  const int planes = layout.separate ? layout.channels : 1, per_pixel = layout.separate ? 1 : layout.channels;
  std::vector<std::vector<unsigned char>> packed(planes, std::vector<unsigned char>(static_cast<std::size_t>(width) * height * per_pixel * bytes));
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::size_t pixel = i / layout.channels;
    const int channel = static_cast<int>(i % layout.channels);
    unsigned char* at = packed[layout.separate ? channel : 0].data() + (pixel * per_pixel + (layout.separate ? 0 : channel)) * bytes;
    const double v = values[i];
    if (layout.format == SAMPLEFORMAT_IEEEFP && layout.bits == 16) {
      std::uint16_t half;
      expected[i] = to_half_and_back(values[i], half);
      std::memcpy(at, &half, 2);
    } else if (layout.format == SAMPLEFORMAT_IEEEFP) {
      const double d = v;
      const float f = values[i];
      expected[i] = f;
      if (layout.bits == 64) std::memcpy(at, &d, 8); else std::memcpy(at, &f, 4);
    } else {
      const bool is_signed = layout.format == SAMPLEFORMAT_INT;
      const double range = std::ldexp(1.0, layout.bits - (is_signed ? 1 : 0)) - 1.0;
      const auto whole = static_cast<std::uint64_t>(std::llround(v * range));
      expected[i] = static_cast<float>(static_cast<double>(whole) / range);
      std::memcpy(at, &whole, static_cast<std::size_t>(bytes));  // little-endian host
    }
  }
  const std::size_t row_bytes = static_cast<std::size_t>(width) * per_pixel * bytes;
  for (int plane = 0; plane < planes; ++plane) {
    if (layout.tiled) {
      std::vector<unsigned char> tile(16 * 16 * per_pixel * bytes);
      for (int ty = 0; ty < height; ty += 16)
        for (int tx = 0; tx < width; tx += 16) {
          std::fill(tile.begin(), tile.end(), 0);
          for (int y = 0; y < 16 && ty + y < height; ++y)
            for (int x = 0; x < 16 && tx + x < width; ++x)
              std::memcpy(tile.data() + (static_cast<std::size_t>(y) * 16 + x) * per_pixel * bytes,
                          packed[plane].data() + (static_cast<std::size_t>(ty + y) * width + tx + x) * per_pixel * bytes,
                          static_cast<std::size_t>(per_pixel * bytes));
          TIFFWriteTile(tiff, tile.data(), tx, ty, 0, static_cast<std::uint16_t>(plane));
        }
    } else {
      for (int y = 0; y < height; ++y)
        TIFFWriteScanline(tiff, packed[plane].data() + y * row_bytes, y, static_cast<std::uint16_t>(plane));
    }
  }
  TIFFClose(tiff);
  return take_file(file);
}

// TIFF layouts OpenCV's decoder refused, as libtiff reads them: every sample where it belongs (BGR order,
// gray and alpha as BGRA), scaled by its type's range, in strips or tiles, either planar layout.
TEST(DecodeImage, ReadsEveryTiffSampleLayout) {
  Fresh fresh;
  const std::vector<TiffLayout> layouts{{3, 32, SAMPLEFORMAT_UINT, false, false}, {1, 32, SAMPLEFORMAT_UINT, false, false},
                                        {3, 32, SAMPLEFORMAT_INT, false, false},  {3, 16, SAMPLEFORMAT_IEEEFP, false, false},
                                        {3, 64, SAMPLEFORMAT_IEEEFP, false, false}, {4, 64, SAMPLEFORMAT_IEEEFP, true, true},
                                        {2, 32, SAMPLEFORMAT_UINT, true, false},  {3, 32, SAMPLEFORMAT_UINT, false, true},
                                        {3, 8, SAMPLEFORMAT_UINT, false, false},  {3, 16, SAMPLEFORMAT_UINT, true, false},
                                        {1, 16, SAMPLEFORMAT_UINT, false, false}, {4, 8, SAMPLEFORMAT_INT, false, true}};
  for (const auto& layout : layouts) {
    const int width = fresh.integer(1, 40), height = fresh.integer(1, 40);
    std::vector<float> values(static_cast<std::size_t>(width) * height * layout.channels);
    for (auto& v : values) v = fresh.uniform();
    std::vector<float> expected;
    const auto bytes = layout_tiff(layout, width, height, values, expected);
    const std::string name = std::to_string(layout.channels) + "x" + std::to_string(layout.bits) + " format " +
                             std::to_string(layout.format) + (layout.tiled ? " tiled" : "") + (layout.separate ? " planar" : "");
    const auto image = decode_image(bytes, "layout.tif", kAnyPixels);
    ASSERT_EQ(image.size.width, width) << name;
    ASSERT_EQ(image.size.height, height) << name;
    ASSERT_EQ(image.channels, layout.channels == 2 ? 4 : layout.channels) << name;
    ASSERT_EQ(image.bytes_per_sample, 4) << name;
    const auto* got = reinterpret_cast<const float*>(image.samples.data());
    for (int p = 0; p < width * height; ++p)
      for (int c = 0; c < image.channels; ++c) {
        // TIFF's R, G, B (A) as OpenCV's B, G, R (A); gray and alpha as gray three times and alpha.
        const int from = layout.channels == 2 ? (c == 3 ? 1 : 0) : layout.channels >= 3 && c < 3 ? 2 - c : c;
        ASSERT_NEAR(got[p * image.channels + c], expected[static_cast<std::size_t>(p) * layout.channels + from], 1e-6f)
            << name << " pixel " << p << " channel " << c;
      }
  }
}

// An 8-bit TIFF written row by row through libtiff with the tags `tag` sets; its bytes.
std::vector<unsigned char> tagged_tiff(int width, int height, int channels, const std::vector<unsigned char>& rows,
                                       const std::function<void(TIFF*)>& tag) {
  const auto file = std::filesystem::temp_directory_path() / ("pastel-tagged-" + std::to_string(::getpid()) + ".tif");
  TIFF* tiff = TIFFOpen(file.c_str(), "w");
  TIFFSetField(tiff, TIFFTAG_IMAGEWIDTH, width);
  TIFFSetField(tiff, TIFFTAG_IMAGELENGTH, height);
  TIFFSetField(tiff, TIFFTAG_SAMPLESPERPIXEL, channels);
  TIFFSetField(tiff, TIFFTAG_BITSPERSAMPLE, 8);
  TIFFSetField(tiff, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
  tag(tiff);
  for (int y = 0; y < height; ++y)
    TIFFWriteScanline(tiff, const_cast<unsigned char*>(rows.data()) + static_cast<std::size_t>(y) * width * channels, y, 0);
  TIFFClose(tiff);
  return take_file(file);
}

// The kinds libtiff renders to RGBA (a palette here) are turned as their orientation tag says, the
// transposing 5 to 8 included (libtiff's own turning only flips); associated alpha is taken out of the colour.
TEST(DecodeImage, TurnsRenderedTiffsAndTakesAssociatedAlphaOut) {
  Fresh fresh;
  const int w = fresh.integer(2, 9), h = fresh.integer(2, 9);
  std::vector<unsigned char> indices(static_cast<std::size_t>(w) * h);
  for (auto& index : indices) index = static_cast<unsigned char>(fresh.integer(0, 255));
  std::vector<std::uint16_t> red(256), green(256), blue(256);
  for (int i = 0; i < 256; ++i) red[i] = static_cast<std::uint16_t>(i * 257), green[i] = static_cast<std::uint16_t>((255 - i) * 257),
                                blue[i] = static_cast<std::uint16_t>((i * 7 % 256) * 257);
  for (int orientation = 1; orientation <= 8; ++orientation) {
    const auto bytes = tagged_tiff(w, h, 1, indices, [&](TIFF* tiff) {
      TIFFSetField(tiff, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_PALETTE);
      TIFFSetField(tiff, TIFFTAG_COLORMAP, red.data(), green.data(), blue.data());
      TIFFSetField(tiff, TIFFTAG_ORIENTATION, orientation);
    });
    const auto image = decode_image(bytes, "palette.tif", kAnyPixels);
    const bool turned = orientation >= 5;
    ASSERT_EQ(image.size.width, turned ? h : w) << orientation;
    ASSERT_EQ(image.channels, 3);
    for (int y = 0; y < image.size.height; ++y)
      for (int x = 0; x < image.size.width; ++x) {
        const std::pair<int, int> from[9] = {{0, 0}, {x, y}, {w - 1 - x, y}, {w - 1 - x, h - 1 - y}, {x, h - 1 - y},
                                             {y, x}, {y, h - 1 - x}, {w - 1 - y, h - 1 - x}, {w - 1 - y, x}};
        const int index = indices[static_cast<std::size_t>(from[orientation].second) * w + from[orientation].first];
        const unsigned char* bgr = image.samples.data() + (static_cast<std::size_t>(y) * image.size.width + x) * 3;
        ASSERT_EQ(bgr[2], red[index] >> 8) << "orientation " << orientation;
        ASSERT_EQ(bgr[1], green[index] >> 8) << "orientation " << orientation;
      }
  }
  // RGBA with associated alpha: colour stored times alpha comes back straight.
  std::vector<unsigned char> rgba, straight;
  for (int i = 0; i < w * h; ++i) {
    const int alpha = fresh.integer(1, 255);
    for (int c = 0; c < 3; ++c) {
      const int value = fresh.integer(0, 255);
      straight.push_back(static_cast<unsigned char>(value));
      rgba.push_back(static_cast<unsigned char>(std::lround(value * alpha / 255.0)));
    }
    rgba.push_back(static_cast<unsigned char>(alpha));
    straight.push_back(static_cast<unsigned char>(alpha));
  }
  const auto bytes = tagged_tiff(w, h, 4, rgba, [](TIFF* tiff) {
    TIFFSetField(tiff, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_RGB);
    const std::uint16_t extra = EXTRASAMPLE_ASSOCALPHA;
    TIFFSetField(tiff, TIFFTAG_EXTRASAMPLES, 1, &extra);
  });
  const auto image = decode_image(bytes, "associated.tif", kAnyPixels);
  ASSERT_EQ(image.channels, 4);
  const auto* got = reinterpret_cast<const float*>(image.samples.data());
  for (int i = 0; i < w * h; ++i) {
    const float alpha = straight[static_cast<std::size_t>(i) * 4 + 3] / 255.0f;
    for (int c = 0; c < 3; ++c)  // BGR; the stored product was rounded to 1/255
      EXPECT_NEAR(got[i * 4 + c], straight[static_cast<std::size_t>(i) * 4 + 2 - c] / 255.0f, 0.5f / 255.0f / alpha + 1e-5f);
  }
}

TEST(DecodeImage, RefusesFormatsItCannotSizeAndSizesOverTheLimit) {
  std::vector<unsigned char> png;
  ASSERT_TRUE(cv::imencode(".png", cv::Mat(30, 40, CV_8UC3, cv::Scalar(10, 20, 30)), png));
  EXPECT_EQ(decode_image(png, "ok.png", 1200).size.width, 40);
  expect_error([&] { decode_image(png, "big.png", 1199); }, "declares 40x30 pixels, more than the 1199");
  const std::string gif = "GIF89a\x28\x00\x1e\x00";
  expect_error([&] { decode_image({gif.begin(), gif.end()}, "x.gif", kAnyPixels); }, "not an image this tool reads");
  expect_error([&] { decode_image({}, "empty.png", kAnyPixels); }, "is empty");
  expect_error([&] { decode_image({png.begin(), png.begin() + 40}, "cut.png", kAnyPixels); }, "not an image the decoders can read (damaged, cut short");
  // A PNG with DICOM's signature at byte 128 would reach OpenCV's DICOM reader, which aborts on it (found by
  // fuzz_image: a WebP header, then DICM).
  auto dicom = png;
  dicom.resize(std::max<std::size_t>(dicom.size(), 132));
  std::copy_n("DICM", 4, dicom.begin() + 128);
  expect_error([&] { decode_image(dicom, "dicom.png", kAnyPixels); }, "DICOM signature");
}

// Every scan of a progressive JPEG and every restart interval is walked to the end-of-image marker; a file
// cut anywhere after its header is refused.
TEST(DecodeImage, RefusesAJpegCutShortWhateverItsLayout) {
  Fresh fresh;
  cv::Mat photo(37, 53, CV_8UC3);
  cv::randu(photo, 0, 255);
  for (const std::vector<int>& params :
       {std::vector<int>{}, {cv::IMWRITE_JPEG_PROGRESSIVE, 1}, {cv::IMWRITE_JPEG_RST_INTERVAL, 2}}) {
    std::vector<unsigned char> jpeg;
    ASSERT_TRUE(cv::imencode(".jpg", photo, jpeg, params));
    ASSERT_TRUE(jpeg_reaches_its_end(jpeg));
    EXPECT_EQ(decode_image(jpeg, "whole.jpg", kAnyPixels).size.height, 37);
    const auto cut = static_cast<std::size_t>(fresh.integer(300, static_cast<int>(jpeg.size()) - 2));
    const std::vector<unsigned char> short_jpeg(jpeg.begin(), jpeg.begin() + static_cast<std::ptrdiff_t>(cut));
    EXPECT_FALSE(jpeg_reaches_its_end(short_jpeg)) << "cut at " << cut << " of " << jpeg.size();
    expect_error([&] { decode_image(short_jpeg, "cut.jpg", kAnyPixels); }, "Premature end of JPEG file");
  }
}

TEST(RegionReaders, ReadPresetsAndMapsAndRefuseMismatches) {
  const StrokeParams fallback = find_preset("building").stroke;
  const auto presets = parse_region_presets(
      R"({"#ff0000": "sky", "#00FF00": {"preset": "leaves", "l": 20}, "default": {"density": 2}})", "p.json", fallback);
  ASSERT_EQ(presets.rows.size(), 3u);
  EXPECT_EQ(presets.rows[0].density, 2.0f);
  EXPECT_EQ(presets.rows[0].length, fallback.length);
  const int red = presets.row_of_color.at(0xff0000), green = presets.row_of_color.at(0x00ff00);
  EXPECT_EQ(presets.rows[green].length, 20.0f);
  EXPECT_EQ(presets.rows[red].length, find_preset("sky").stroke.length);
  cv::Mat map(4, 6, CV_8UC3, cv::Scalar(0, 0, 255));  // red, in OpenCV's BGR
  map.at<cv::Vec3b>(1, 2) = cv::Vec3b(0, 255, 0);
  map.at<cv::Vec3b>(3, 5) = cv::Vec3b(1, 2, 3);
  std::vector<unsigned char> png;
  ASSERT_TRUE(cv::imencode(".png", map, png));
  const auto rows = decode_region_map(png, "map.png", {6, 4}, presets.row_of_color);
  ASSERT_EQ(rows.size(), 24u);
  EXPECT_EQ(rows[0], red);
  EXPECT_EQ(rows[1 * 6 + 2], green);
  EXPECT_EQ(rows[3 * 6 + 5], 0) << "a colour the JSON does not name takes the default row";
  expect_error([&] { decode_region_map(png, "map.png", {4, 6}, presets.row_of_color); }, "is 6x4 but the image is 4x6");
  // A documented bound is inside the range, though the float field holds 0.01 a little under the double.
  const auto lowest = parse_region_presets(R"({"#010203": {"density": 0.01, "l": 400, "w": 100}})", "p.json", fallback);
  for (const auto& row : lowest.rows) EXPECT_NO_THROW(validate(row));
  for (const auto& [json, reason] : std::vector<std::pair<std::string, std::string>>{
           {R"({"#12345g": "sky"})", "not of the form #rrggbb"},
           {R"({"#123456": {"S": 4294967296}})", "\"S\" must be an integer in [0, 200]"},
           {R"({"#123456": {"spread": 3}})", "unknown key \"spread\""},
           {R"({"#123456": {"pencils": "red"}})", "region presets 'p.json'"},
           {R"([1, 2])", "must be a JSON object"},
           {R"({"#123456": "sky", "#123456": "sky")", "not valid JSON"},
           {R"({"#1abf13": "sky", "#1abf13": "leaves"})", "names \"#1abf13\" twice"},
           {R"({"#1abf13": {"l": 3, "l": 4}})", "names \"l\" twice"}}) {
    expect_error([&] { parse_region_presets(json, "p.json", fallback); }, reason);
  }
}

}  // namespace
}  // namespace pastel::test
