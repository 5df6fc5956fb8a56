/* Coherent lines: the flow-based difference of Gaussians of Kang, Lee & Chui (Coherent line drawing, NPAR
 * 2007) along the edge tangent flow `etf` (unit tangents, float2 per pixel). Step 1 is dog_across; step 2,
 * the smoothing along the flow curve, is the line integral convolution of lic.cl over that response (a
 * box along the curve of the variance of Kang's Gaussian G_σm); step 3, the soft threshold, is in
 * lines_composite. */

/* Step 1 (eq. 6): across the flow, along the gradient direction n = (-t.y, t.x), the luminance weighted by
 * f(s) = G_σc(s) - ρ G_σs(s) (σs = 1.6 σc) for s in [-reach, reach]; `weights` holds f at s = 0..reach, each
 * Gaussian normalized over the taps. A work-item takes 8 pixels of a row as float8 lanes (lanes.h). */
__kernel void dog_across(__global const float* luma, __global const float2* etf, int width, int height,
                         __constant float* weights, int reach, __global float* across) {
  const int x = 8 * (int)get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  /* Lanes past the row's end repeat its last pixel and are not written. */
  const int8 column = min(x + (int8)(0, 1, 2, 3, 4, 5, 6, 7), width - 1);
  const int8 own = y * width + column;
  __global const float* field = (__global const float*)etf;
  const float8 nx = -gather(field, 2 * own + 1), ny = gather(field, 2 * own);
  const float8 px = convert_float8(column), py = (float8)((float)y);
  float8 sum = weights[0] * gather(luma, own);
  for (int s = 1; s <= reach; ++s) {
    const float d = (float)s;
    sum += weights[s] * (sample_scalar(luma, cells_at(width, height, px + d * nx, py + d * ny)) +
                         sample_scalar(luma, cells_at(width, height, px - d * nx, py - d * ny)));
  }
  float out[8];
  vstore8(sum, 0, out);
  for (int lane = 0; lane < min(8, width - x); ++lane) across[y * width + x + lane] = out[lane];
}

/* The line darkness of eq. 8 made soft: -tanh(sharpness H) where the smoothed response H is negative, else 0. */
inline float line_darkness(float response, float sharpness) {
  return response < 0.0f ? -tanh(sharpness * response) : 0.0f;
}

/* The lines laid over a picture: where they are dark, the picture takes the line's colour (its own times
 * `shade`; with `black`, near black), by `strength` times the darkness, more on the paper's peaks, so a line
 * breaks a little where the paper dips, as a stick's does. */
__kernel void lines_composite(__global const float4* picture, __global const float* response,
                              __global const float* paper, int count, float sharpness, float strength, float shade,
                              float grain, int black, __global float4* out) {
  const int i = get_global_id(0);
  if (i >= count) return;
  const float3 color = picture[i].xyz;
  const float3 ink = black ? (float3)(0.06f, 0.06f, 0.07f) : color * shade;
  const float darkness = line_darkness(response[i], sharpness);
  const float alpha = clamp(strength * darkness * (1.0f + grain * (2.0f * paper[i] - 1.0f)), 0.0f, 1.0f);
  out[i] = (float4)(mix(color, ink, alpha), 1.0f);
}

/* Pencil outlines drawn from the lines: darkness times `strength`, times the pressure of a hand that presses
 * harder and lighter along a stroke (the paper's height: full above 0.6, none below 0.2), so a line thins
 * and breaks a little as graphite does. `with_regions` keeps the larger of that and the region outlines. */
__kernel void line_outlines(__global const float* response, __global const float* paper,
                            __global const float* region_outlines, int with_regions, int count, float sharpness,
                            float strength, __global float* outline) {
  const int i = get_global_id(0);
  if (i >= count) return;
  float value = strength * line_darkness(response[i], sharpness) * smoothstep(0.2f, 0.6f, paper[i]);
  if (with_regions) value = fmax(value, region_outlines[i]);
  outline[i] = value;
}
