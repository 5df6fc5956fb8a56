/* Separable Gaussian blur and box reduction of images of `channels` floats a pixel (1 or 4), an argument
 * rather than a define, so that one program serves both (each program compiled costs a cold start about
 * 0.3 s); the blur uses scipy's "reflect" border (d c b a | a b c d), so segmentation matches scikit-image's
 * preprocessing. */

inline int reflect_index(int i, int n) {
  /* Radii never exceed the image size here except on tiny images, so loop until inside. */
  while (i < 0 || i >= n) i = (i < 0) ? -i - 1 : 2 * n - i - 1;
  return i;
}

/* One pass of the separable blur along x (axis 0) or y (axis 1). A work-item blurs 8 consecutive floats of
 * a row (8 / channels pixels) as one float8, each tap one vector load and multiply-add: PoCL left the
 * one-pixel-a-work-item form scalar (the pencil ETF's two passes at 1024x678: 10.3 ms against 1.2, medians
 * of 5). The taps are added in the same order as there, so the results are the same to the bit. */
__kernel void blur_pass(__global const float* src, __global float* dst, int width, int height, int channels,
                        __constant float* weights, int radius, int axis) {
  const int row_floats = width * channels;
  const int first = 8 * (int)get_global_id(0);
  const int y = get_global_id(1);
  if (first >= row_floats || y >= height) return;
  __global float* out = dst + y * row_floats + first;
  if (axis == 0) {
    __global const float* row = src + y * row_floats;
    const int reach = radius * channels;
    if (first >= reach && first + 8 + reach <= row_floats) {
      float8 sum = (float8)(0.0f);
      for (int k = 0; k <= 2 * radius; ++k) sum += weights[k] * vload8(0, row + first - reach + k * channels);
      vstore8(sum, 0, out);
    } else {
      for (int f = first; f < min(first + 8, row_floats); ++f) {
        const int x = f / channels, channel = f % channels;
        float sum = 0.0f;
        for (int k = -radius; k <= radius; ++k)
          sum += weights[k + radius] * row[reflect_index(x + k, width) * channels + channel];
        out[f - first] = sum;
      }
    }
  } else if (first + 8 <= row_floats) {
    float8 sum = (float8)(0.0f);
    if (y >= radius && y + radius < height) {
      __global const float* tap = src + (y - radius) * row_floats + first;
      for (int k = 0; k <= 2 * radius; ++k, tap += row_floats) sum += weights[k] * vload8(0, tap);
    } else {
      for (int k = -radius; k <= radius; ++k)
        sum += weights[k + radius] * vload8(0, src + reflect_index(y + k, height) * row_floats + first);
    }
    vstore8(sum, 0, out);
  } else {
    for (int f = first; f < row_floats; ++f) {
      float sum = 0.0f;
      for (int k = -radius; k <= radius; ++k)
        sum += weights[k + radius] * src[reflect_index(y + k, height) * row_floats + f];
      out[f - first] = sum;
    }
  }
}

/* The mean of each factor x factor box of `image` (the boxes at the right and bottom edges cut short), a
 * work-item per channel of a reduced pixel. */
__kernel void reduce_box(__global const float* image, int width, int height, int channels, int factor,
                         int small_width, int small_height, __global float* small) {
  const int u = get_global_id(0) / channels, channel = get_global_id(0) % channels;
  const int v = get_global_id(1);
  if (u >= small_width || v >= small_height) return;
  const int x0 = u * factor, y0 = v * factor;
  const int x1 = min(width, x0 + factor), y1 = min(height, y0 + factor);
  float sum = 0.0f;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) sum += image[(y * width + x) * channels + channel];
  small[(v * small_width + u) * channels + channel] = sum / (float)((x1 - x0) * (y1 - y0));
}
