/* Edge tangent flow (Kang, Lee & Chui 2007), from the Sobel gradient and its maximum.
 *
 * The iteration works on padded planes (x, y of the tangent and e, below): `pad` zero tangents on every side
 * and each row rounded up to whole float8, so a work-item takes 8 neighbouring pixels of a row and every tap
 * is one unaligned vector load with no bounds test. A zero tangent adds nothing to the sum, exactly as a tap
 * outside the image that is skipped. */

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

/* The padded planes from the gradient: t0, the gradient turned 90 degrees and normalized (also written to
 * `etf`, the result when there are no iterations); ĝ, the magnitude over its maximum (written back to
 * `magnitude`); and e = exp(-2 η ĝ), which turns the magnitude weight into a ratio (see etf_iterate). The
 * padding of both tangent buffers is cleared here, once. Without `iterating` only `etf` and `magnitude` are
 * written (nothing reads the planes), over the image alone (pad 0), and e is not computed (its exp took half
 * the kernel's time). */
__kernel void etf_initialize(__global const float2* gradient, __global float* magnitude,
                             __global const float* maxima, int max_index, int width, int height, int pad,
                             int row_width, int rows, float eta, int iterating, __global float* tangent,
                             __global float* spare, __global float* decay, __global float2* etf) {
  const int px = get_global_id(0);
  const int py = get_global_id(1);
  if (px >= row_width || py >= rows) return;
  const int plane = row_width * rows;
  const int p = py * row_width + px;
  const int x = px - pad;
  const int y = py - pad;
  float2 t = (float2)(0.0f);
  float e = 1.0f;
  if (x >= 0 && x < width && y >= 0 && y < height) {
    const int i = y * width + x;
    const float2 g = gradient[i];
    const float len = length(g);
    t = len > 0.0f ? (float2)(-g.y, g.x) / len : (float2)(0.0f);
    const float m = maxima[max_index];
    const float normalized = m > 0.0f ? magnitude[i] / m : 0.0f;
    magnitude[i] = normalized;
    if (iterating) e = exp(-2.0f * eta * normalized);
    etf[i] = t;
  }
  if (!iterating) return;
  tangent[p] = t.x;
  tangent[plane + p] = t.y;
  spare[p] = 0.0f;
  spare[plane + p] = 0.0f;
  decay[p] = e;
}

/* One iteration for 8 pixels of a row: t'(x) = normalize(Σ_{|y-x|<r} φ w_m w_d t(y)). A pixel whose sum
 * vanishes keeps zero: it has no defined direction and later takes its region's. φ w_d = sign(d)|d| = d, and
 * w_m = (1 + tanh(η(ĝy - ĝx))) / 2 = 1 / (1 + e_y / e_x) = e_x / (e_x + e_y) with e = exp(-2ηĝ),
 * so the inner loop has a division where it had a tanh. The last iteration writes `etf` (float2 a pixel)
 * instead of padded planes. */
__kernel void etf_iterate(__global const float* tangent_in, __global const float* decay, int width, int height,
                          int pad, int row_width, int rows, int radius, int last, __global float* tangent_out,
                          __global float2* etf) {
  const int x = 8 * (int)get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  const int plane = row_width * rows;
  const int centre = (y + pad) * row_width + pad + x;
  const float8 tx = vload8(0, tangent_in + centre);
  const float8 ty = vload8(0, tangent_in + plane + centre);
  const float8 ex = vload8(0, decay + centre);
  float8 sum_x = (float8)(0.0f);
  float8 sum_y = (float8)(0.0f);
  const int r2 = radius * radius;
  for (int dy = 1 - radius; dy < radius; ++dy) {
    /* The disk's half-width on this row: the largest dx with dx^2 + dy^2 < r^2. */
    int span = (int)sqrt((float)(r2 - 1 - dy * dy));
    while (span * span > r2 - 1 - dy * dy) --span;
    while ((span + 1) * (span + 1) <= r2 - 1 - dy * dy) ++span;
    const int row = centre + dy * row_width;
    for (int dx = -span; dx <= span; ++dx) {
      const float8 yx = vload8(0, tangent_in + row + dx);
      const float8 yy = vload8(0, tangent_in + plane + row + dx);
      const float8 w = (tx * yx + ty * yy) * ex / (ex + vload8(0, decay + row + dx));
      sum_x += w * yx;
      sum_y += w * yy;
    }
  }
  const float8 len = sqrt(sum_x * sum_x + sum_y * sum_y);
  const int8 defined = (len > 1e-20f) & ((int8)(x) + (int8)(0, 1, 2, 3, 4, 5, 6, 7) < (int8)(width));
  const float8 out_x = select((float8)(0.0f), sum_x / len, defined);
  const float8 out_y = select((float8)(0.0f), sum_y / len, defined);
  if (!last) {
    vstore8(out_x, 0, tangent_out + centre);
    vstore8(out_y, 0, tangent_out + plane + centre);
    return;
  }
  float lanes_x[8], lanes_y[8];
  vstore8(out_x, 0, lanes_x);
  vstore8(out_y, 0, lanes_y);
  for (int l = 0; l < min(8, width - x); ++l) etf[y * width + x + l] = (float2)(lanes_x[l], lanes_y[l]);
}
