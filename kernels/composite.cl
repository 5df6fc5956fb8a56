/* Layered rendering over the paper (pastel paper §5). */

/* L_0 = paper colour times its texture; then, bottom to top,
 *   media: L_i = D_i C_i + (1 - D_i)^2 L_{i-1}      alpha: L_i = D_i C_i + (1 - D_i) L_{i-1}
 * Pigment catches on the paper's peaks: D is scaled by 1 + grain (2h - 1). `mode` is one of the COMPOSITE_*
 * below; a branch the same for every work-item, where a program per mode cost a compilation each.
 * COMPOSITE_CHARCOAL (one layer): charcoal is opaque and near black, so tone comes from coverage. The layer's tone
 * asks for the coverage that gives it over bare paper, and the paper's height decides where it lands: on
 * every peak above 1 - coverage (heights stretched to about uniform), softened over `grain`, so the lights
 * show the paper's tooth and the darks fill it. */
#define COMPOSITE_MEDIA 0
#define COMPOSITE_ALPHA 1
#define COMPOSITE_CHARCOAL 2

inline float3 charcoal_over(float3 bare_paper, float4 layer, float grain, float h) {
  const float3 luma_weights = (float3)(0.299f, 0.587f, 0.114f);
  const float3 black = (float3)(0.06f, 0.06f, 0.07f);
  const float bare = dot(bare_paper, luma_weights);
  const float density = clamp(layer.w, 0.0f, 1.0f);
  const float tone = density * dot(layer.xyz, luma_weights) + (1.0f - density) * bare;
  const float need = clamp((bare - tone) / (bare - dot(black, luma_weights)), 0.0f, 1.0f);
  /* Artists leave the lights to the paper: coverage grows slower than the tone asks at first. */
  const float pressed = need * sqrt(need);
  const float covered = clamp(pressed + grain * 8.0f * pressed * (1.0f - pressed) * (h - 0.5f), 0.0f, 1.0f);
  return mix(bare_paper, black, covered);
}

__kernel void composite_layers(__global const float4* filtered, __global const float* paper, int count,
                               float4 paper_color, float paper_texture, float grain, int mode,
                               __global float4* out) {
  const int i = get_global_id(0);
  if (i >= count) return;
  const float h = paper[i];
  float3 result = paper_color.xyz * (1.0f - paper_texture * (1.0f - h));
  if (mode == COMPOSITE_CHARCOAL) {
    result = charcoal_over(result, filtered[i], grain, h);
  } else {
    for (int l = 0; l < LAYERS; ++l) {
      const float4 layer = filtered[l * count + i];
      const float d = clamp(layer.w * (1.0f + grain * (2.0f * h - 1.0f)), 0.0f, 1.0f);
      const float keep = mode == COMPOSITE_ALPHA ? 1.0f - d : (1.0f - d) * (1.0f - d);
      result = d * layer.xyz + keep * result;
    }
  }
  out[i] = (float4)(clamp(result, 0.0f, 1.0f), 1.0f);
}
