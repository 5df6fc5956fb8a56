#include "apps/image_header.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace pastel {

namespace {

const unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

// Random access to the first bytes of an image, from a file (only what the header needs is read) or memory.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  // Exactly `count` bytes at `offset`, or false.
  virtual bool read(std::uint64_t offset, unsigned char* out, std::size_t count) = 0;
  // Up to `count` bytes from the start (a text header).
  std::string prefix(std::size_t count) {
    std::string text;
    unsigned char byte = 0;
    for (std::size_t i = 0; i < count && read(i, &byte, 1); ++i) text.push_back(static_cast<char>(byte));
    return text;
  }
};

class FileSource : public ByteSource {
 public:
  explicit FileSource(const std::string& path) : file_(path, std::ios::binary) {}
  bool read(std::uint64_t offset, unsigned char* out, std::size_t count) override {
    file_.clear();
    file_.seekg(static_cast<std::streamoff>(offset));
    return file_.read(reinterpret_cast<char*>(out), static_cast<std::streamsize>(count)).good();
  }

 private:
  std::ifstream file_;
};

class MemorySource : public ByteSource {
 public:
  explicit MemorySource(const std::vector<unsigned char>& bytes) : bytes_(bytes) {}
  bool read(std::uint64_t offset, unsigned char* out, std::size_t count) override {
    if (offset > bytes_.size() || count > bytes_.size() - offset) return false;
    if (count > 0) std::memcpy(out, bytes_.data() + offset, count);  // an empty vector's data() may be null
    return true;
  }

 private:
  const std::vector<unsigned char>& bytes_;
};

std::uint32_t big_endian(const unsigned char* p, int bytes) {
  std::uint32_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}
std::uint32_t little_endian(const unsigned char* p, int bytes) {
  std::uint32_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

std::optional<ImageSize> sized(std::uint64_t width, std::uint64_t height) {
  // Dimensions beyond int are reported as the largest int: still far over any budget.
  const auto clamp = [](std::uint64_t v) { return static_cast<int>(std::min<std::uint64_t>(v, 0x7fffffff)); };
  if (width == 0 || height == 0) return std::nullopt;
  return ImageSize{clamp(width), clamp(height)};
}

bool starts_with(const unsigned char* head, const char* magic) {
  return std::memcmp(head, magic, std::strlen(magic)) == 0;
}

std::optional<ImageSize> jpeg_size(ByteSource& source) {
  // Markers after SOI; a start-of-frame (C0-CF but C4, C8, CC) holds height then width.
  std::uint64_t at = 2;
  unsigned char marker[4];
  for (int markers = 0; markers < 100000 && source.read(at, marker, 2); ++markers) {
    if (marker[0] != 0xff) return std::nullopt;
    if (marker[1] == 0xff) {  // fill byte
      ++at;
      continue;
    }
    if (!source.read(at + 2, marker + 2, 2)) return std::nullopt;
    const std::uint32_t length = big_endian(marker + 2, 2);
    const unsigned char type = marker[1];
    if (type >= 0xc0 && type <= 0xcf && type != 0xc4 && type != 0xc8 && type != 0xcc) {
      unsigned char frame[5];
      if (!source.read(at + 4, frame, 5)) return std::nullopt;
      return sized(big_endian(frame + 3, 2), big_endian(frame + 1, 2));
    }
    if (length < 2) return std::nullopt;
    at += 2 + length;
  }
  return std::nullopt;
}

std::optional<ImageSize> tiff_size(ByteSource& source, bool little) {
  const auto read = [&](std::uint64_t at, int bytes) -> std::optional<std::uint32_t> {
    unsigned char b[4];
    if (!source.read(at, b, static_cast<std::size_t>(bytes))) return std::nullopt;
    return little ? little_endian(b, bytes) : big_endian(b, bytes);
  };
  const auto directory = read(4, 4);
  if (!directory) return std::nullopt;
  const auto entries = read(*directory, 2);
  if (!entries) return std::nullopt;
  // As libtiff reads them: the first of duplicated tags, one value of an unsigned integer type.
  std::optional<std::uint32_t> width, height;
  for (std::uint32_t e = 0; e < *entries && e < 4096; ++e) {
    const std::uint64_t at = *directory + 2 + 12ull * e;
    const auto tag = read(at, 2), type = read(at + 2, 2), count = read(at + 4, 4);
    if (!tag || !type || !count) return std::nullopt;
    if (*tag != 256 && *tag != 257) continue;
    const int bytes = *type == 1 ? 1 : *type == 3 ? 2 : *type == 4 ? 4 : 0;  // BYTE, SHORT, LONG
    if (bytes == 0 || *count != 1) return std::nullopt;
    auto& field = *tag == 256 ? width : height;
    if (!field) field = read(at + 8, bytes);
    if (!field) return std::nullopt;
  }
  if (!width || !height) return std::nullopt;
  return sized(*width, *height);
}

std::optional<ImageSize> webp_size(ByteSource& source) {
  unsigned char chunk[30];
  if (!source.read(0, chunk, sizeof chunk)) return std::nullopt;
  if (starts_with(chunk + 12, "VP8 ")) {  // lossy: a key frame's start code, then 14-bit sizes
    if (chunk[23] != 0x9d || chunk[24] != 0x01 || chunk[25] != 0x2a) return std::nullopt;
    return sized(little_endian(chunk + 26, 2) & 0x3fff, little_endian(chunk + 28, 2) & 0x3fff);
  }
  if (starts_with(chunk + 12, "VP8L")) {  // lossless: a signature byte, then width - 1 and height - 1 in 14 bits
    if (chunk[20] != 0x2f) return std::nullopt;
    const std::uint32_t bits = little_endian(chunk + 21, 4);
    return sized((bits & 0x3fff) + 1, ((bits >> 14) & 0x3fff) + 1);
  }
  if (starts_with(chunk + 12, "VP8X")) {  // extended: the canvas, 24 bits each, minus one
    return sized(little_endian(chunk + 24, 3) + 1ull, little_endian(chunk + 27, 3) + 1ull);
  }
  return std::nullopt;
}

// PBM, PGM, PPM (P1-P6) and PFM (PF, Pf): whitespace-separated width and height, '#' comments between.
std::optional<ImageSize> pnm_size(const std::string& header) {
  std::uint64_t values[2] = {0, 0};
  std::size_t at = 2;
  for (auto& value : values) {
    while (at < header.size() && (std::isspace(static_cast<unsigned char>(header[at])) || header[at] == '#')) {
      if (header[at] == '#') {
        while (at < header.size() && header[at] != '\n' && header[at] != '\r') ++at;
      } else {
        ++at;
      }
    }
    if (at >= header.size() || !std::isdigit(static_cast<unsigned char>(header[at]))) return std::nullopt;
    for (int digits = 0; at < header.size() && std::isdigit(static_cast<unsigned char>(header[at])); ++at) {
      if (++digits > 12) return std::nullopt;
      value = value * 10 + static_cast<std::uint64_t>(header[at] - '0');
    }
    // A comment glued to a number ("1146#...") is read one way here and another by OpenCV's decoder, which
    // then sized the picture from other digits (2 GB for a 25-byte map): such a header is refused.
    if (at < header.size() && header[at] == '#') return std::nullopt;
  }
  return sized(values[0], values[1]);
}

// PAM (P7): "WIDTH n" and "HEIGHT n" lines before "ENDHDR".
std::optional<ImageSize> pam_size(const std::string& header) {
  std::istringstream lines(header.substr(2));
  std::string line;
  std::uint64_t width = 0, height = 0;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string key;
    std::uint64_t value = 0;
    if (!(words >> key)) continue;
    if (key == "ENDHDR") return sized(width, height);
    if (key == "WIDTH" && words >> value) width = value;
    if (key == "HEIGHT" && words >> value) height = value;
  }
  return std::nullopt;
}

// Radiance: header lines up to an empty one, then the resolution "-Y h +X w" (or X first: w then h).
std::optional<ImageSize> radiance_size(const std::string& header) {
  const auto blank = header.find("\n\n");
  if (blank == std::string::npos) return std::nullopt;
  std::istringstream resolution(header.substr(blank + 2, header.find('\n', blank + 2) - (blank + 2)));
  std::string first, second;
  std::uint64_t a = 0, b = 0;
  if (!(resolution >> first >> a >> second >> b) || first.size() != 2 || second.size() != 2) return std::nullopt;
  if (first[1] == 'Y' && second[1] == 'X') return sized(b, a);
  if (first[1] == 'X' && second[1] == 'Y') return sized(a, b);
  return std::nullopt;
}

// JPEG 2000: the codestream's SIZ segment (image extent less its offset), bare or in a JP2 file's box.
std::optional<ImageSize> codestream_size(ByteSource& source, std::uint64_t at) {
  unsigned char siz[24];
  if (!source.read(at, siz, sizeof siz) || siz[2] != 0xff || siz[3] != 0x51) return std::nullopt;
  const std::uint64_t width = big_endian(siz + 8, 4), height = big_endian(siz + 12, 4);
  const std::uint64_t left = big_endian(siz + 16, 4), top = big_endian(siz + 20, 4);
  if (left >= width || top >= height) return std::nullopt;
  return sized(width - left, height - top);
}

std::optional<ImageSize> jp2_size(ByteSource& source, std::uint64_t begin, std::uint64_t end) {
  std::uint64_t at = begin;
  for (int boxes = 0; boxes < 1000 && at + 8 <= end; ++boxes) {
    unsigned char box[16];
    if (!source.read(at, box, 8)) return std::nullopt;
    std::uint64_t length = big_endian(box, 4), header = 8;
    if (length == 1) {  // a 64-bit length follows the type
      if (!source.read(at + 8, box + 8, 8)) return std::nullopt;
      length = (static_cast<std::uint64_t>(big_endian(box + 8, 4)) << 32) | big_endian(box + 12, 4);
      header = 16;
    } else if (length == 0) {  // to the end
      length = end - at;
    }
    if (length < header || length > end - at) return std::nullopt;
    // The decoder takes the size from the codestream, whatever the header box says.
    if (starts_with(box + 4, "jp2c")) return codestream_size(source, at + header);
    at += length;
  }
  return std::nullopt;
}

std::optional<ImageSize> image_size(ByteSource& source, std::uint64_t length) {
  unsigned char head[26] = {};
  if (!source.read(0, head, std::min<std::uint64_t>(length, sizeof head))) return std::nullopt;
  if (std::equal(kPngSignature, kPngSignature + 8, head) && starts_with(head + 12, "IHDR")) {
    return sized(big_endian(&head[16], 4), big_endian(&head[20], 4));
  }
  if (head[0] == 0xff && head[1] == 0xd8) return jpeg_size(source);
  if (starts_with(head, "II\x2a") && head[3] == 0) return tiff_size(source, true);
  if (starts_with(head, "MM") && head[2] == 0 && head[3] == 42) return tiff_size(source, false);
  if (starts_with(head, "BM")) {
    // The info header's size says its kind: OS/2's 12 bytes hold 16-bit sizes; Windows' (36 bytes and
    // more) signed 32-bit ones (a negative height: top-down rows).
    const std::uint32_t info = little_endian(&head[14], 4);
    if (info == 12) return sized(little_endian(&head[18], 2), little_endian(&head[20], 2));
    if (info < 36) return std::nullopt;
    const auto width = static_cast<std::int32_t>(little_endian(&head[18], 4));
    const auto height = static_cast<std::int32_t>(little_endian(&head[22], 4));
    return sized(static_cast<std::uint64_t>(std::abs(static_cast<std::int64_t>(width))),
                 static_cast<std::uint64_t>(std::abs(static_cast<std::int64_t>(height))));
  }
  if (starts_with(head, "RIFF") && starts_with(head + 8, "WEBP")) return webp_size(source);
  if (head[0] == 0x59 && head[1] == 0xa6 && head[2] == 0x6a && head[3] == 0x95) {  // Sun raster
    return sized(big_endian(&head[4], 4), big_endian(&head[8], 4));
  }
  if (head[0] == 0xff && head[1] == 0x4f && head[2] == 0xff && head[3] == 0x51) return codestream_size(source, 0);
  static const unsigned char jp2[12] = {0, 0, 0, 0x0c, 'j', 'P', ' ', ' ', 0x0d, 0x0a, 0x87, 0x0a};
  if (std::equal(jp2, jp2 + 12, head)) return jp2_size(source, 0, length);
  if (head[0] == 'P' && ((head[1] >= '1' && head[1] <= '7') || head[1] == 'F' || head[1] == 'f')) {
    const auto header = source.prefix(4096);
    return head[1] == '7' ? pam_size(header) : pnm_size(header);
  }
  if (starts_with(head, "#?RADIANCE") || starts_with(head, "#?RGBE")) return radiance_size(source.prefix(4096));
  return std::nullopt;
}

}  // namespace

std::optional<ImageSize> read_image_size(const std::string& path) {
  // Only a regular file: opening a FIFO would block (load_image refuses the others with a message).
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) return std::nullopt;
  const auto length = std::filesystem::file_size(path, error);
  if (error) return std::nullopt;
  FileSource source(path);
  return image_size(source, length);
}

std::optional<ImageSize> declared_image_size(const std::vector<unsigned char>& bytes) {
  MemorySource source(bytes);
  return image_size(source, bytes.size());
}

bool jpeg_reaches_its_end(const std::vector<unsigned char>& bytes) {
  std::size_t at = 2;
  while (at + 1 < bytes.size()) {
    if (bytes[at] != 0xff) return false;
    const unsigned char type = bytes[at + 1];
    if (type == 0xff) {  // fill byte
      ++at;
      continue;
    }
    if (type == 0xd9) return true;  // end of image
    if ((type >= 0xd0 && type <= 0xd7) || type == 0x01) {  // restart markers and TEM stand alone
      at += 2;
      continue;
    }
    if (at + 3 >= bytes.size()) return false;
    at += 2 + ((static_cast<std::size_t>(bytes[at + 2]) << 8) | bytes[at + 3]);
    if (type != 0xda) continue;
    // A scan's entropy-coded data runs to the next marker: 0xff not followed by a stuffed 0 or a restart.
    while (at + 1 < bytes.size() &&
           !(bytes[at] == 0xff && bytes[at + 1] != 0 && !(bytes[at + 1] >= 0xd0 && bytes[at + 1] <= 0xd7))) {
      ++at;
    }
  }
  return false;
}

bool is_png(const std::vector<unsigned char>& bytes) {
  return bytes.size() >= 8 && std::equal(kPngSignature, kPngSignature + 8, bytes.begin());
}

bool is_jpeg(const std::vector<unsigned char>& bytes) { return bytes.size() >= 2 && bytes[0] == 0xff && bytes[1] == 0xd8; }

bool is_tiff(const std::vector<unsigned char>& bytes) {
  return bytes.size() >= 4 && ((bytes[0] == 'I' && bytes[1] == 'I' && bytes[2] == 42 && bytes[3] == 0) ||
                               (bytes[0] == 'M' && bytes[1] == 'M' && bytes[2] == 0 && bytes[3] == 42));
}

}  // namespace pastel
