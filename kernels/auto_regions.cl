/* The automatic region map (--preset auto): the per-pixel features its regions are judged by (on the photo
 * reduced by blur.cl's reduce_box), and the coarse regions carried back to full resolution along the
 * photo's edges. */

inline float8 srgb_to_linear(float8 c) {
  return select(pow((c + 0.055f) / 1.055f, 2.4f), c / 12.92f, isless(c, 0.04045f));
}

inline float8 lab_f(float8 t) { return select(7.787f * t + 16.0f / 116.0f, cbrt(t), isgreater(t, 0.008856f)); }

/* Per pixel: CIE L*a*b* (D65) of the sRGB colour, its squared norm (for the colour variance), the gradient
 * energy |g|^2, whether the pixel is on a strong edge (|g| > edge_threshold), and whether its colour is
 * skin-like (Chai & Ngan's YCbCr box: Cr in [133, 173], Cb in [77, 127], on 8-bit values, and not dark). The
 * last lane is padding. A work-item takes 8 pixels as float8 lanes, so the power functions are vector ones. */
__kernel void pixel_features(__global const float4* rgb, __global const float2* gradient, int count,
                             float edge_threshold, __global float8* features) {
  const int first = get_global_id(0) * 8;
  if (first >= count) return;
  float8 r, g, b, gx, gy;
  for (int k = 0; k < 8; ++k) {
    const int i = min(first + k, count - 1);
    const float4 c = clamp(rgb[i], 0.0f, 1.0f);
    const float2 d = gradient[i];
    r[k] = c.x;
    g[k] = c.y;
    b[k] = c.z;
    gx[k] = d.x;
    gy[k] = d.y;
  }
  const float8 lr = srgb_to_linear(r), lg = srgb_to_linear(g), lb = srgb_to_linear(b);
  const float8 fx = lab_f((0.412453f * lr + 0.357580f * lg + 0.180423f * lb) / 0.950456f);
  const float8 fy = lab_f(0.212671f * lr + 0.715160f * lg + 0.072169f * lb);
  const float8 fz = lab_f((0.019334f * lr + 0.119193f * lg + 0.950227f * lb) / 1.088754f);
  const float8 l_star = 116.0f * fy - 16.0f, a_star = 500.0f * (fx - fy), b_star = 200.0f * (fy - fz);
  const float8 energy = gx * gx + gy * gy;
  const float8 y8 = 255.0f * (0.299f * r + 0.587f * g + 0.114f * b);
  const float8 cr = 0.713f * (255.0f * r - y8) + 128.0f;
  const float8 cb = 0.564f * (255.0f * b - y8) + 128.0f;
  const int8 skin = (cr >= 133.0f) & (cr <= 173.0f) & (cb >= 77.0f) & (cb <= 127.0f) & (y8 > 40.0f);
  const int8 edge = energy > edge_threshold * edge_threshold;
  const float8 norm = l_star * l_star + a_star * a_star + b_star * b_star;
  for (int k = 0; k < 8 && first + k < count; ++k) {
    features[first + k] = (float8)(l_star[k], a_star[k], b_star[k], norm[k], energy[k], edge[k] ? 1.0f : 0.0f,
                                   skin[k] ? 1.0f : 0.0f, 0.0f);
  }
}

/* A full-resolution pixel takes, of the coarse regions at the four analysis pixels around it, the one whose
 * mean colour is nearest its own (the first of equals, in the order below), so region borders follow the
 * photo's edges rather than the analysis grid. Its parameter row is that region's. */
__kernel void upsample_regions(__global const float4* rgb, int width, int height, __global const uint* coarse,
                               int small_width, int small_height, float inverse_factor,
                               __global const float4* region_color, __global const uchar* region_row,
                               __global uchar* param_labels) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  const float u = ((float)x + 0.5f) * inverse_factor - 0.5f;
  const float v = ((float)y + 0.5f) * inverse_factor - 0.5f;
  const int u0 = clamp((int)floor(u), 0, small_width - 1), v0 = clamp((int)floor(v), 0, small_height - 1);
  const int u1 = min(u0 + 1, small_width - 1), v1 = min(v0 + 1, small_height - 1);
  const uint candidates[4] = {coarse[v0 * small_width + u0], coarse[v0 * small_width + u1],
                              coarse[v1 * small_width + u0], coarse[v1 * small_width + u1]};
  const float3 own = rgb[y * width + x].xyz;
  uint best = candidates[0];
  float3 d = own - region_color[best].xyz;
  float best_distance = dot(d, d);
  for (int k = 1; k < 4; ++k) {
    d = own - region_color[candidates[k]].xyz;
    const float distance = dot(d, d);
    if (distance < best_distance) {
      best_distance = distance;
      best = candidates[k];
    }
  }
  param_labels[y * width + x] = region_row[best];
}
