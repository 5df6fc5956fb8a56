/* Pencil drawing: white noise, line integral convolution, outlines, and the graphite layer. */

/* Sun & Huang §4.2 (-D RULE_REGION): with I the intensity and R_i its region's mean (both 0..255),
 * T_j = k_j (1 - I/255) and k_j = λ_j (1 - I/255), j = 1 where I <= R_i and 2 above; the pixel is max_j
 * if P > T_j, else min_j (min < 0 means R_i). The classic LIC filter (-D RULE_CLASSIC): white with
 * probability I/255, else black. noise in [0,1]. */
__kernel void pencil_noise(__global const float* luma, __global const uint* labels,
                           __global const float4* region_color, int count, uint seed, float lambda1,
                           float lambda2, float max1, float max2, float min1, float min2,
                           __global float* noise) {
  const int i = get_global_id(0);
  if (i >= count) return;
  const float intensity = 255.0f * luma[i];
  const float p = pastel_uniform(seed, PASTEL_STREAM_PENCIL_NOISE, (uint)i);
#ifdef RULE_CLASSIC
  noise[i] = p < intensity / 255.0f ? 1.0f : 0.0f;
#else
  const float region_mean = 255.0f * region_color[labels[i]].w;
  const float dark = 1.0f - intensity / 255.0f;
  const bool lower = intensity <= region_mean;
  const float threshold = (lower ? lambda1 : lambda2) * dark * dark;
  const float high = lower ? max1 : max2;
  const float low_setting = lower ? min1 : min2;
  const float low = low_setting < 0.0f ? region_mean : low_setting;
  noise[i] = (p > threshold ? high : low) / 255.0f;
#endif
}

/* The four pixels around p (centres at integer coordinates, clamped at the border) and p's weights. */
typedef struct {
  int i00, i10, i01, i11;
  float fx, fy;
} bilinear_cell;

inline bilinear_cell cell_at(int width, int height, float2 p) {
  const float2 q = clamp(p, (float2)(0.0f), (float2)((float)(width - 1), (float)(height - 1)));
  const int x0 = min((int)q.x, max(width - 2, 0));
  const int y0 = min((int)q.y, max(height - 2, 0));
  const int x1 = min(x0 + 1, width - 1);
  const int y1 = min(y0 + 1, height - 1);
  bilinear_cell c;
  c.i00 = y0 * width + x0;
  c.i10 = y0 * width + x1;
  c.i01 = y1 * width + x0;
  c.i11 = y1 * width + x1;
  c.fx = q.x - (float)x0;
  c.fy = q.y - (float)y0;
  return c;
}

inline float sample_scalar(__global const float* image, int width, int height, float2 p) {
  const bilinear_cell c = cell_at(width, height, p);
  return mix(mix(image[c.i00], image[c.i10], c.fx), mix(image[c.i01], image[c.i11], c.fx), c.fy);
}

/* The direction field at p with each corner's sign turned to agree with `previous` first: a direction and
 * its negation are the same stroke, and averaging them raw would cancel. */
inline float2 sample_direction(__global const float2* field, int width, int height, float2 p, float2 previous) {
  const bilinear_cell c = cell_at(width, height, p);
  float2 a = field[c.i00], b = field[c.i10], d = field[c.i01], e = field[c.i11];
  a = dot(a, previous) < 0.0f ? -a : a;
  b = dot(b, previous) < 0.0f ? -b : b;
  d = dot(d, previous) < 0.0f ? -d : d;
  e = dot(e, previous) < 0.0f ? -e : e;
  const float2 v = mix(mix(a, b, c.fx), mix(d, e, c.fx), c.fy);
  const float len = length(v);
  return len > 1e-6f ? v / len : (float2)(0.0f);
}

/* Line integral convolution (Cabral & Leedom): the box average of the noise over the streamline through
 * the pixel, traced `steps` steps of `step` pixels each way. The streamline stops at the image border, where
 * the field vanishes, and (-D SHARP_BOUNDARIES) where it would enter another region; noise is sampled
 * bilinearly, or at the nearest pixel with sharp boundaries so nothing crosses them. */
__kernel void line_integral_convolution(__global const float* noise, __global const float2* field,
                                        __global const uint* labels, int width, int height, int steps, float step,
                                        __global float* lic) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  const float2 start = (float2)((float)x, (float)y);
  float sum = noise[y * width + x];
  int count = 1;
#ifdef SHARP_BOUNDARIES
  const uint own_label = labels[y * width + x];
#endif
  for (int direction = -1; direction <= 1; direction += 2) {
    float2 p = start;
    float2 v = (float)direction * field[y * width + x];
    for (int k = 0; k < steps; ++k) {
      if (dot(v, v) < 0.25f) break;
      p += step * v;
      if (p.x < -0.5f || p.y < -0.5f || p.x > (float)width - 0.5f || p.y > (float)height - 0.5f) break;
#ifdef SHARP_BOUNDARIES
      /* The nearest pixel, whose region was checked: a bilinear sample would mix in the neighbour across. */
      const int nx = clamp((int)floor(p.x + 0.5f), 0, width - 1);
      const int ny = clamp((int)floor(p.y + 0.5f), 0, height - 1);
      if (labels[ny * width + nx] != own_label) break;
      sum += noise[ny * width + nx];
#else
      sum += sample_scalar(noise, width, height, p);
#endif
      ++count;
      v = sample_direction(field, width, height, p, v);
    }
  }
  lic[y * width + x] = sum / (float)count;
}

/* Region outlines: `strength` times the boundary mask filtered by a 3x3 tent, so outlines are thin and not
 * jagged (the mask marks both sides of a boundary). */
__kernel void outlines(__global const uchar* boundary, int width, int height, float strength,
                       __global float* outline) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  float sum = 0.0f, total = 0.0f;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int xx = x + dx, yy = y + dy;
      if (xx < 0 || yy < 0 || xx >= width || yy >= height) continue;
      const float w = (float)((2 - abs(dx)) * (2 - abs(dy)));
      sum += w * (float)boundary[yy * width + xx];
      total += w;
    }
  outline[y * width + x] = strength * sum / total;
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
