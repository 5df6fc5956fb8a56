/* For kernels that take 8 pixels of a row as float8 lanes (PoCL runs a work-item's loop as scalar code, so
 * the lanes are where its vector units come from): per-lane loads and bilinear samples. */

/* The four pixels around each of 8 points (centres at integer coordinates, clamped at the border) and the
 * points' weights. */
typedef struct {
  int8 i00, i10, i01, i11;
  float8 fx, fy;
} bilinear_cells;

inline bilinear_cells cells_at(int width, int height, float8 px, float8 py) {
  const float8 qx = clamp(px, 0.0f, (float)(width - 1));
  const float8 qy = clamp(py, 0.0f, (float)(height - 1));
  const int8 x0 = min(convert_int8(qx), max(width - 2, 0));
  const int8 y0 = min(convert_int8(qy), max(height - 2, 0));
  const int8 x1 = min(x0 + 1, width - 1);
  const int8 y1 = min(y0 + 1, height - 1);
  bilinear_cells c;
  c.i00 = y0 * width + x0;
  c.i10 = y0 * width + x1;
  c.i01 = y1 * width + x0;
  c.i11 = y1 * width + x1;
  c.fx = qx - convert_float8(x0);
  c.fy = qy - convert_float8(y0);
  return c;
}

/* One value per lane from lane-chosen places: the only part of a lane-wise step that is not a vector
 * instruction. */
inline float8 gather(__global const float* values, int8 index) {
  return (float8)(values[index.s0], values[index.s1], values[index.s2], values[index.s3], values[index.s4],
                  values[index.s5], values[index.s6], values[index.s7]);
}

/* The image bilinear at the cells' points. */
inline float8 sample_scalar(__global const float* image, bilinear_cells c) {
  return mix(mix(gather(image, c.i00), gather(image, c.i10), c.fx),
             mix(gather(image, c.i01), gather(image, c.i11), c.fx), c.fy);
}
