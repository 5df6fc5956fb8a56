/* The thick convolution filter of the pastel paper (eq. 4), exact form:
 *
 *   C(x) = 1/V(x) Σ_θ G_σ1(θ) Σ_{s=-S..S} Σ_{t=-T..T} G_σ2(|I(x) - I(y)|) N(y),
 *   y = x + s u(θx + θ) + t u⊥(θx + θ),
 *
 * with θ over `angle_count` evenly spaced angles in [-τ, τ] and N sampled at the nearest pixel (of a lattice
 * shifted by sample_offset, 0 normally: other offsets measure how much the result owes to the rounding).
 * Samples outside the image, or (with -D SHARP_BOUNDARIES) in another segmentation region, are skipped.
 * It filters all LAYERS planes of premultiplied noise (d c, d) with the same weights and writes
 * (C, D) = (conv(d c) / conv(d), conv(d)) per plane. strokes[region] = (l, w, S, T, tau, ...).
 * G_σ2 comes from a table of INTENSITY_STEPS + 1 samples over |ΔI| in [0, 1], linearly interpolated
 * (error about 1e-6 of the weight): an exp per sample cost half the filter's time. */

__kernel void thick_filter(__global const float4* noise, __global const float* luma, __global const float2* direction,
                           __global const uchar* param_labels, __global const float8* strokes,
                           __global const uint* labels, int width, int height, float angle_step,
                           float angle_sigma_ratio, float sample_offset, __constant float* intensity_weight,
                           int first_layer, __global float4* filtered) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  const int i = y * width + x;
  const float8 stroke = strokes[param_labels[i]];
  const int along = (int)stroke.s2;
  const int across = (int)stroke.s3;
  const float spread = stroke.s4;
  const int angle_count = spread > 0.0f ? 2 * (int)ceil(spread / angle_step) + 1 : 1;
  const float angle_sigma = angle_sigma_ratio * spread;
  const float centre_luma = luma[i];
#ifdef SHARP_BOUNDARIES
  const uint own_label = labels[i];
#endif
  const float2 dir = direction[i];
  const float base_angle = atan2(dir.y, dir.x);
  float4 acc[LAYERS];
  for (int l = 0; l < LAYERS; ++l) acc[l] = (float4)(0.0f);
  float total = 0.0f;
  const int pixels = width * height;
  for (int a = 0; a < angle_count; ++a) {
    const float theta = angle_count > 1 ? -spread + (2.0f * spread) * (float)a / (float)(angle_count - 1) : 0.0f;
    const float angle_weight = angle_count > 1 ? exp(-theta * theta / (2.0f * angle_sigma * angle_sigma)) : 1.0f;
    const float cs = cos(base_angle + theta);
    const float sn = sin(base_angle + theta);
    for (int s = -along; s <= along; ++s) {
      for (int t = -across; t <= across; ++t) {
        const float fx = (float)x + (float)s * cs - (float)t * sn;
        const float fy = (float)y + (float)s * sn + (float)t * cs;
        const int sx = (int)floor(fx + 0.5f + sample_offset);
        const int sy = (int)floor(fy + 0.5f + sample_offset);
        if (sx < 0 || sy < 0 || sx >= width || sy >= height) continue;
        const int j = sy * width + sx;
#ifdef SHARP_BOUNDARIES
        if (labels[j] != own_label) continue;
#endif
        const float u = fmin(fabs(centre_luma - luma[j]), 1.0f) * (float)INTENSITY_STEPS;
        const int k = min((int)u, INTENSITY_STEPS - 1);
        const float w = angle_weight * mix(intensity_weight[k], intensity_weight[k + 1], u - (float)k);
        total += w;
        for (int l = 0; l < LAYERS; ++l) acc[l] += w * noise[(first_layer + l) * pixels + j];
      }
    }
  }
  for (int l = 0; l < LAYERS; ++l) {
    const float4 m = total > 0.0f ? acc[l] / total : (float4)(0.0f);
    const float3 c = m.w > 1e-6f ? m.xyz / m.w : (float3)(0.0f);
    filtered[l * pixels + i] = (float4)(c, m.w);
  }
}
