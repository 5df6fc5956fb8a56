/* The detail pass: Hertzmann's coarse-to-fine refinement (Painterly rendering with curved brush strokes of
 * multiple sizes, SIGGRAPH 1998) adapted to bold noise. After the coarse layers, short thin strokes of the
 * photo's colour are laid along the stroke field only where the picture so far, blurred at the stroke scale,
 * differs from the photo blurred alike by more than a threshold. The strokes are the line integral
 * convolution of sparse seeds along the field (lic.cl), so each is a streak a few pixels long. */

/* The picture's difference from the photo, and in w the photo's gradient magnitude over its maximum: one
 * blur of this gives both the blurred difference (a blur is linear) and the photo's structure nearby. */
__kernel void detail_difference(__global const float4* coarse, __global const float4* photo,
                                __global const float* magnitude, int count, __global float4* difference) {
  const int i = get_global_id(0);
  if (i >= count) return;
  difference[i] = (float4)(coarse[i].xyz - photo[i].xyz, magnitude[i]);
}

/* Where to refine (`mask`: strength times a smoothstep of the blurred RGB difference from threshold to twice
 * it, times one of the blurred structure from 0.04 to 0.15: flat parts the coarse layers got merely a shade
 * wrong stay as they are) and the stroke seeds (`seeds`: 1 with probability `seed_share`). */
__kernel void detail_mask(__global const float4* blurred, int count, float threshold, float strength, uint seed,
                          float seed_share, __global float* mask, __global float* seeds) {
  const int i = get_global_id(0);
  if (i >= count) return;
  const float4 b = blurred[i];
  mask[i] = strength * smoothstep(threshold, 2.0f * threshold, length(b.xyz)) * smoothstep(0.04f, 0.15f, b.w);
  seeds[i] = pastel_uniform(seed, PASTEL_STREAM_DETAIL_NOISE, (uint)i) < seed_share ? 1.0f : 0.0f;
}

/* A pixel is covered where its streak is denser than the seeds on average (by `spread`, about one standard
 * deviation of the convolution), and more on the paper's peaks, as pastel catches them. `monochrome` lays
 * the photo's luminance instead of its colour (charcoal). */
__kernel void detail_composite(__global const float4* coarse, __global const float4* photo, __global const float* mask,
                               __global const float* streaks, __global const float* paper, int count, float seed_share,
                               float spread, float grain, int monochrome, __global float4* picture) {
  const int i = get_global_id(0);
  if (i >= count) return;
  const float covered = clamp((streaks[i] - seed_share + spread) / (2.0f * spread), 0.0f, 1.0f);
  const float alpha = clamp(mask[i] * covered * (1.0f + grain * (2.0f * paper[i] - 1.0f)), 0.0f, 1.0f);
  float3 color = clamp(photo[i].xyz, 0.0f, 1.0f);
  if (monochrome) color = (float3)(dot(color, (float3)(0.299f, 0.587f, 0.114f)));
  picture[i] = (float4)(mix(coarse[i].xyz, color, alpha), 1.0f);
}
