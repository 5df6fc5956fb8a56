/* Edge tangent flow (Kang, Lee & Chui 2007). */

/* t0: the gradient turned 90 degrees and normalized; ĝ: the magnitude over its maximum. */
__kernel void etf_initialize(__global const float2* gradient, __global float* magnitude,
                             __global const float* maxima, int max_index, int count, __global float2* tangent) {
  const int i = get_global_id(0);
  if (i >= count) return;
  const float2 g = gradient[i];
  const float len = length(g);
  tangent[i] = len > 0.0f ? (float2)(-g.y, g.x) / len : (float2)(0.0f);
  const float m = maxima[max_index];
  magnitude[i] = m > 0.0f ? magnitude[i] / m : 0.0f;
}

/* One iteration: t'(x) = normalize(Σ_{|y-x|<r} φ w_m w_d t(y)). A pixel whose sum vanishes keeps zero:
 * it has no defined direction and later takes its region's. */
__kernel void etf_iterate(__global const float2* tangent_in, __global const float* magnitude, int width, int height,
                          int radius, float eta, __global float2* tangent_out) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  const float2 tx = tangent_in[y * width + x];
  const float gx = magnitude[y * width + x];
  float2 sum = (float2)(0.0f);
  const int r2 = radius * radius;
  for (int dy = -radius; dy <= radius; ++dy) {
    const int yy = y + dy;
    if (yy < 0 || yy >= height) continue;
    for (int dx = -radius; dx <= radius; ++dx) {
      const int xx = x + dx;
      if (xx < 0 || xx >= width || dx * dx + dy * dy >= r2) continue;
      const float2 ty = tangent_in[yy * width + xx];
      const float d = dot(tx, ty);
      const float wm = 0.5f * (1.0f + tanh(eta * (magnitude[yy * width + xx] - gx)));
      /* φ·w_d = sign(d)·|d| = d */
      sum += (d * wm) * ty;
    }
  }
  const float len = length(sum);
  tangent_out[y * width + x] = len > 1e-20f ? sum / len : (float2)(0.0f);
}
