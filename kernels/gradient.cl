/* Separable Gaussian blur, box reduction and the Sobel gradient.
 * The blur and the reduction are generic over -D PIXEL (float or float4); the blur uses scipy's "reflect"
 * border (d c b a | a b c d), so segmentation matches scikit-image's preprocessing. */

#ifdef PIXEL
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
#endif

/* Sobel with replicated borders: the gradient (gx, gy) and its magnitude. */
__kernel void sobel(__global const float* luma, int width, int height, __global float2* gradient,
                    __global float* magnitude) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  const int xm = max(x - 1, 0), xp = min(x + 1, width - 1);
  const int ym = max(y - 1, 0), yp = min(y + 1, height - 1);
#define L(xx, yy) luma[(yy) * width + (xx)]
  const float gx = (L(xp, ym) + 2.0f * L(xp, y) + L(xp, yp)) - (L(xm, ym) + 2.0f * L(xm, y) + L(xm, yp));
  const float gy = (L(xm, yp) + 2.0f * L(x, yp) + L(xp, yp)) - (L(xm, ym) + 2.0f * L(x, ym) + L(xp, ym));
#undef L
  gradient[y * width + x] = (float2)(gx, gy);
  magnitude[y * width + x] = sqrt(gx * gx + gy * gy);
}

/* The maximum in two deterministic steps: per row, then over the rows (one work-item), stored after them. */
__kernel void row_maximum(__global const float* values, int width, int height, __global float* row_max) {
  const int y = get_global_id(0);
  if (y >= height) return;
  float m = 0.0f;
  for (int x = 0; x < width; ++x) m = fmax(m, values[y * width + x]);
  row_max[y] = m;
}

__kernel void maximum_of(__global float* values, int count) {
  float m = 0.0f;
  for (int i = 0; i < count; ++i) m = fmax(m, values[i]);
  values[count] = m;
}
