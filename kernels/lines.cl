/* Coherent lines: the flow-based difference of Gaussians of Kang, Lee & Chui (Coherent line drawing, NPAR
 * 2007) along the edge tangent flow `etf` (unit tangents, float2 per pixel). Step 1 is dog_across; step 2,
 * the smoothing along the flow curve, is the line integral convolution of lic.cl over that response (a
 * box along the curve of the variance of Kang's Gaussian G_σm); step 3, the soft threshold, is in
 * lines_composite. */

inline float bilinear(__global const float* image, int width, int height, float2 p) {
  p = clamp(p, (float2)(0.0f), (float2)((float)(width - 1), (float)(height - 1)));
  const int x0 = min((int)p.x, max(width - 2, 0)), y0 = min((int)p.y, max(height - 2, 0));
  const int x1 = min(x0 + 1, width - 1), y1 = min(y0 + 1, height - 1);
  const float fx = p.x - (float)x0, fy = p.y - (float)y0;
  const float top = mix(image[y0 * width + x0], image[y0 * width + x1], fx);
  const float bottom = mix(image[y1 * width + x0], image[y1 * width + x1], fx);
  return mix(top, bottom, fy);
}

/* Step 1 (eq. 6): across the flow, along the gradient direction n = (-t.y, t.x), the luminance weighted by
 * f(s) = G_σc(s) - ρ G_σs(s) (σs = 1.6 σc) for s in [-reach, reach]; `weights` holds f at s = 0..reach, each
 * Gaussian normalized over the taps. */
__kernel void dog_across(__global const float* luma, __global const float2* etf, int width, int height,
                         __constant float* weights, int reach, __global float* across) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  const float2 t = etf[y * width + x];
  const float2 n = (float2)(-t.y, t.x);
  const float2 p = (float2)((float)x, (float)y);
  float sum = weights[0] * luma[y * width + x];
  for (int s = 1; s <= reach; ++s) {
    sum += weights[s] * (bilinear(luma, width, height, p + (float)s * n) + bilinear(luma, width, height, p - (float)s * n));
  }
  across[y * width + x] = sum;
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
