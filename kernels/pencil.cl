/* Pencil drawing: white noise, outlines, the tone the graphite follows, and the graphite layer (the line
 * integral convolution between them is lic.cl). */

/* Sun & Huang §4.2 (classic == 0): with I the intensity and R_i its region's mean (both 0..255),
 * T_j = k_j (1 - I/255) and k_j = λ_j (1 - I/255), j = 1 where I <= R_i and 2 above; the pixel is max_j
 * if P > T_j, else min_j (min < 0 means R_i). The classic LIC filter (classic != 0): white with
 * probability I/255, else black. noise in [0,1]. */
__kernel void pencil_noise(__global const float* luma, __global const uint* labels,
                           __global const float4* region_color, int count, uint seed, float lambda1,
                           float lambda2, float max1, float max2, float min1, float min2, int classic,
                           __global float* noise) {
  const int i = get_global_id(0);
  if (i >= count) return;
  const float intensity = 255.0f * luma[i];
  const float p = pastel_uniform(seed, PASTEL_STREAM_PENCIL_NOISE, (uint)i);
  if (classic) {
    noise[i] = p < intensity / 255.0f ? 1.0f : 0.0f;
    return;
  }
  const float region_mean = 255.0f * region_color[labels[i]].w;
  const float dark = 1.0f - intensity / 255.0f;
  const bool lower = intensity <= region_mean;
  const float threshold = (lower ? lambda1 : lambda2) * dark * dark;
  const float high = lower ? max1 : max2;
  const float low_setting = lower ? min1 : min2;
  const float low = low_setting < 0.0f ? region_mean : low_setting;
  noise[i] = (p > threshold ? high : low) / 255.0f;
}

/* Region outlines without the label map's stair steps: the boundary mask (which marks both sides of a
 * boundary) averaged over a 5x5 binomial window, then a smoothstep from 0.2 to 0.5 of it. Averaging then
 * thresholding rounds the mask's corners and steps into a smooth band (a morphological smoothing of the
 * contour) whose edge is antialiased; `strength` is the darkness. */
__kernel void outlines(__global const uchar* boundary, int width, int height, float strength,
                       __global float* outline) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  const float binomial[5] = {1.0f, 4.0f, 6.0f, 4.0f, 1.0f};
  float sum = 0.0f, total = 0.0f;
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      const int xx = x + dx, yy = y + dy;
      if (xx < 0 || yy < 0 || xx >= width || yy >= height) continue;
      const float w = binomial[dx + 2] * binomial[dy + 2];
      sum += w * (float)boundary[yy * width + xx];
      total += w;
    }
  outline[y * width + x] = strength * smoothstep(0.2f, 0.5f, sum / total);
}

/* The graphite layer for compositing: colour `graphite`, density D = 1 - tone (1 - outline), where tone is
 * the LIC result (1 white, 0 black). */
__kernel void pencil_layer(__global const float* lic, __global const float* outline, int count, float4 graphite,
                           __global float4* layer) {
  const int i = get_global_id(0);
  if (i >= count) return;
  const float density = 1.0f - clamp(lic[i], 0.0f, 1.0f) * (1.0f - clamp(outline[i], 0.0f, 1.0f));
  layer[i] = (float4)(graphite.xyz, density);
}

/* A reduced image read back at full-size pixel (x, y): bilinear between the centres of its boxes. */
inline float read_reduced(__global const float* small, int small_width, int small_height, int factor, int x, int y) {
  const float u = clamp(((float)x + 0.5f) / (float)factor - 0.5f, 0.0f, (float)(small_width - 1));
  const float v = clamp(((float)y + 0.5f) / (float)factor - 0.5f, 0.0f, (float)(small_height - 1));
  const int u0 = (int)u, v0 = (int)v;
  const int u1 = min(u0 + 1, small_width - 1), v1 = min(v0 + 1, small_height - 1);
  const float fu = u - (float)u0, fv = v - (float)v0;
  const float top = mix(small[v0 * small_width + u0], small[v0 * small_width + u1], fu);
  const float bottom = mix(small[v1 * small_width + u0], small[v1 * small_width + u1], fu);
  return mix(top, bottom, fv);
}

/* The photo's tone for the LIC result: its tone blurred (`lic_blurred`) is brought to what the blurred photo
 * (`luma_blurred`) asks of a graphite layer over paper, lic_target = (T - graphite) / (paper - graphite), by one
 * factor per pixel (at most 1.5), so the hatching keeps its texture while dark parts turn dark; `strength`
 * blends from the paper's own tone (0) to the photo's (1). Both blurs are of images reduced by `reduction` (blur.cl: reduce_box). */
__kernel void follow_tone(__global const float* lic, __global const float* lic_blurred,
                          __global const float* luma_blurred, int width, int height, int reduction, int small_width,
                          int small_height, float graphite, float paper, float strength, __global float* toned) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  const int i = y * width + x;
  const float photo = read_reduced(luma_blurred, small_width, small_height, reduction, x, y);
  const float target = clamp((photo - graphite) / (paper - graphite), 0.0f, 1.0f);
  const float factor = clamp(target / fmax(read_reduced(lic_blurred, small_width, small_height, reduction, x, y), 1e-3f), 0.0f, 1.5f);
  toned[i] = clamp(lic[i] * mix(1.0f, factor, strength), 0.0f, 1.0f);
}
