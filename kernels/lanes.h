/* For kernels that take 8 pixels of a row as float8 lanes (PoCL runs a work-item's loop as scalar code, so
 * the lanes are where its vector units come from): per-lane loads and bilinear samples. */

/* The four pixels around each of 8 points (centres at integer coordinates, clamped at the border) and the
 * points' weights. A cell's right corners are its left corners' neighbours in memory (`paired`) unless the
 * image is one pixel wide, where they are the same pixels. */
typedef struct {
  int8 i00, i10, i01, i11;
  float8 fx, fy;
  int paired;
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
  c.paired = width > 1;
  return c;
}

/* One value per lane from lane-chosen places: the only part of a lane-wise step that is not a vector
 * instruction. */
inline float8 gather(__global const float* values, int8 index) {
  return (float8)(values[index.s0], values[index.s1], values[index.s2], values[index.s3], values[index.s4],
                  values[index.s5], values[index.s6], values[index.s7]);
}

/* The values at `index` and at the pixels right of it, one two-value load a lane (`paired`), else one
 * value for both. */
inline void gather_pairs(__global const float* values, int8 index, int paired, float8* left, float8* right) {
  if (!paired) {
    *left = *right = gather(values, index);
    return;
  }
  const float2 p0 = vload2(0, values + index.s0), p1 = vload2(0, values + index.s1);
  const float2 p2 = vload2(0, values + index.s2), p3 = vload2(0, values + index.s3);
  const float2 p4 = vload2(0, values + index.s4), p5 = vload2(0, values + index.s5);
  const float2 p6 = vload2(0, values + index.s6), p7 = vload2(0, values + index.s7);
  *left = (float8)(p0.x, p1.x, p2.x, p3.x, p4.x, p5.x, p6.x, p7.x);
  *right = (float8)(p0.y, p1.y, p2.y, p3.y, p4.y, p5.y, p6.y, p7.y);
}

/* The image bilinear at the cells' points. */
inline float8 sample_scalar(__global const float* image, bilinear_cells c) {
  float8 v00, v10, v01, v11;
  gather_pairs(image, c.i00, c.paired, &v00, &v10);
  gather_pairs(image, c.i01, c.paired, &v01, &v11);
  return mix(mix(v00, v10, c.fx), mix(v01, v11, c.fx), c.fy);
}
