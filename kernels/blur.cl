/* Separable Gaussian blur and box reduction, generic over -D PIXEL (float or float4); the blur uses scipy's
 * "reflect" border (d c b a | a b c d), so segmentation matches scikit-image's preprocessing. */

inline int reflect_index(int i, int n) {
  /* Radii never exceed the image size here except on tiny images, so loop until inside. */
  while (i < 0 || i >= n) i = (i < 0) ? -i - 1 : 2 * n - i - 1;
  return i;
}

/* One pass of the separable blur along x (axis 0) or y (axis 1). */
__kernel void blur_pass(__global const PIXEL* src, __global PIXEL* dst, int width, int height,
                        __constant float* weights, int radius, int axis) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  PIXEL sum = (PIXEL)(0.0f);
  const int along = axis == 0 ? x : y, extent = axis == 0 ? width : height;
  if (along >= radius && along + radius < extent) {
    /* Away from the border no tap reflects: a plain strided loop the compiler vectorizes. */
    const int stride = axis == 0 ? 1 : width;
    int j = y * width + x - radius * stride;
    for (int k = 0; k <= 2 * radius; ++k, j += stride) sum += weights[k] * src[j];
  } else {
    for (int k = -radius; k <= radius; ++k) {
      const int j = axis == 0 ? y * width + reflect_index(x + k, width) : reflect_index(y + k, height) * width + x;
      sum += weights[k + radius] * src[j];
    }
  }
  dst[y * width + x] = sum;
}

/* The mean of each factor x factor box of `image` (the boxes at the right and bottom edges cut short). */
__kernel void reduce_box(__global const PIXEL* image, int width, int height, int factor, int small_width,
                         int small_height, __global PIXEL* small) {
  const int u = get_global_id(0);
  const int v = get_global_id(1);
  if (u >= small_width || v >= small_height) return;
  const int x0 = u * factor, y0 = v * factor;
  const int x1 = min(width, x0 + factor), y1 = min(height, y0 + factor);
  PIXEL sum = (PIXEL)(0.0f);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) sum += image[y * width + x];
  small[v * small_width + u] = sum / (float)((x1 - x0) * (y1 - y0));
}
