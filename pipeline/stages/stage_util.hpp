#pragma once
#include <boost/compute/buffer.hpp>
#include <boost/compute/exception/opencl_error.hpp>
#include <string>
#include <vector>

#include "host/error.hpp"
#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"

namespace pastel {

inline BufferSpec image_buffer(const std::string& name, ImageSize size, std::size_t bytes_per_pixel,
                               View view = View::None, int planes = 1) {
  return {name,  size.pixels() * bytes_per_pixel * static_cast<std::size_t>(planes), view, size.width, size.height,
          planes};
}

// Blocking, so `values` may go out of scope right after.
template <class T>
void upload(StageContext& context, const std::string& buffer, const std::vector<T>& values) {
  context.write(context.buffer(buffer), 0, values.size() * sizeof(T), values.data());
}

template <class T>
std::vector<T> download(StageContext& context, const std::string& buffer, std::size_t count) {
  std::vector<T> values(count);
  context.read(context.buffer(buffer), 0, count * sizeof(T), values.data());
  return values;
}

// `count` values of the buffer to read on the host until the stage ends, in place where the device can
// (map_read): where a copy into a new vector would do as well, but the values are many.
template <class T>
const T* host_view(StageContext& context, const std::string& buffer, std::size_t count) {
  return static_cast<const T*>(context.map_read(context.buffer(buffer), 0, count * sizeof(T)));
}

// `value` to `digits` significant digits, for messages ("1.3e+11", "0.063").
std::string rounded(double value, int digits);
// A duration for a person: "40 s", "12 min" (two significant digits).
std::string duration_words(double seconds);

// scipy.ndimage's default truncation (4 sigma), so the segmentation blur matches scikit-image.
int gaussian_radius(float sigma);
std::vector<float> gaussian_weights(float sigma);

// Exclusive prefix sums of the first `count` uints of `values` into `sums` (kernels/scan.cl); `totals` holds
// scan_block_count(count) uints.
constexpr std::size_t kScanBlock = 1024;
inline std::size_t scan_block_count(std::size_t count) { return (count + kScanBlock - 1) / kScanBlock; }
inline ProgramKey scan_program() { return {"scan.cl", ""}; }
void exclusive_scan(StageContext& context, compute::buffer& values, compute::buffer& sums, compute::buffer& totals,
                    std::size_t count);

// Separable Gaussian of `source` into `target`, through `scratch`, of `channels` floats a pixel (1 or 4).
inline ProgramKey blur_program() { return {"blur.cl", ""}; }
void gaussian_blur(StageContext& context, compute::buffer& source, compute::buffer& scratch, compute::buffer& target,
                   ImageSize size, float sigma, int channels);

}  // namespace pastel
