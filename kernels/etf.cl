/* Edge tangent flow (Kang, Lee & Chui 2007). */

/* t0: the gradient turned 90 degrees and normalized; ĝ: the magnitude over its maximum; and
 * e = exp(-2 η ĝ), which turns the magnitude weight into a ratio (see etf_iterate). */
__kernel void etf_initialize(__global const float2* gradient, __global float* magnitude,
                             __global const float* maxima, int max_index, int count, float eta,
                             __global float2* tangent, __global float* decay) {
  const int i = get_global_id(0);
  if (i >= count) return;
  const float2 g = gradient[i];
  const float len = length(g);
  tangent[i] = len > 0.0f ? (float2)(-g.y, g.x) / len : (float2)(0.0f);
  const float m = maxima[max_index];
  const float normalized = m > 0.0f ? magnitude[i] / m : 0.0f;
  magnitude[i] = normalized;
  decay[i] = exp(-2.0f * eta * normalized);
}

/* One iteration: t'(x) = normalize(Σ_{|y-x|<r} φ w_m w_d t(y)). A pixel whose sum vanishes keeps zero:
 * it has no defined direction and later takes its region's. φ w_d = sign(d)|d| = d, and
 * w_m = (1 + tanh(η(ĝy - ĝx))) / 2 = 1 / (1 + e_y / e_x) = e_x / (e_x + e_y) with e = exp(-2ηĝ),
 * so the inner loop has a division where it had a tanh. */
__kernel void etf_iterate(__global const float2* tangent_in, __global const float* decay, int width, int height,
                          int radius, __global float2* tangent_out) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  const float2 tx = tangent_in[y * width + x];
  const float ex = decay[y * width + x];
  float2 sum = (float2)(0.0f);
  const int r2 = radius * radius;
  const int y0 = max(y - radius + 1, 0);
  const int y1 = min(y + radius - 1, height - 1);
  for (int yy = y0; yy <= y1; ++yy) {
    /* The disk's half-width on this row: the largest dx with dx^2 + dy^2 < r^2. */
    const int dy = yy - y;
    int span = (int)sqrt((float)(r2 - 1 - dy * dy));
    while (span * span > r2 - 1 - dy * dy) --span;
    while ((span + 1) * (span + 1) <= r2 - 1 - dy * dy) ++span;
    const int x0 = max(x - span, 0);
    const int x1 = min(x + span, width - 1);
    __global const float2* row_t = tangent_in + yy * width;
    __global const float* row_e = decay + yy * width;
    for (int xx = x0; xx <= x1; ++xx) {
      const float2 ty = row_t[xx];
      sum += (dot(tx, ty) * ex / (ex + row_e[xx])) * ty;
    }
  }
  const float len = length(sum);
  tangent_out[y * width + x] = len > 1e-20f ? sum / len : (float2)(0.0f);
}
