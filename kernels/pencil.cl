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

/* The four pixels around each of 8 points (centres at integer coordinates, clamped at the border) and the
 * points' weights. */
typedef struct {
  int8 i00, i10, i01, i11;
  float8 fx, fy;
} bilinear_cells;

inline bilinear_cells cells_at(int width, int height, float8 px, float8 py) {
  const float8 qx = clamp(px, 0.0f, (float)(width - 1));
  const float8 qy = clamp(py, 0.0f, (float)(height - 1));
  const int8 x0 = min(convert_int8(qx), max(width - 2, 0));
  const int8 y0 = min(convert_int8(qy), max(height - 2, 0));
  const int8 x1 = min(x0 + 1, width - 1);
  const int8 y1 = min(y0 + 1, height - 1);
  bilinear_cells c;
  c.i00 = y0 * width + x0;
  c.i10 = y0 * width + x1;
  c.i01 = y1 * width + x0;
  c.i11 = y1 * width + x1;
  c.fx = qx - convert_float8(x0);
  c.fy = qy - convert_float8(y0);
  return c;
}

/* One value per lane from lane-chosen places: the only part of a strip's step that is not a vector
 * instruction. */
inline float8 gather(__global const float* values, int8 index) {
  return (float8)(values[index.s0], values[index.s1], values[index.s2], values[index.s3], values[index.s4],
                  values[index.s5], values[index.s6], values[index.s7]);
}

inline int8 gather_labels(__global const uint* labels, int8 index) {
  return (int8)(labels[index.s0], labels[index.s1], labels[index.s2], labels[index.s3], labels[index.s4],
                labels[index.s5], labels[index.s6], labels[index.s7]);
}

inline float8 sample_scalar(__global const float* image, bilinear_cells c) {
  return mix(mix(gather(image, c.i00), gather(image, c.i10), c.fx),
             mix(gather(image, c.i01), gather(image, c.i11), c.fx), c.fy);
}

/* The corner's direction (x at 2 i and y at 2 i + 1 of the interleaved field) with its sign turned to agree
 * with `previous`: a direction and its negation are the same stroke, and averaging them raw would cancel. */
inline void aligned_corner(__global const float* field, int8 index, float8 previous_x, float8 previous_y,
                           float8* x, float8* y) {
  const float8 cx = gather(field, 2 * index), cy = gather(field, 2 * index + 1);
  const int8 flip = cx * previous_x + cy * previous_y < 0.0f;
  *x = select(cx, -cx, flip);
  *y = select(cy, -cy, flip);
}

/* The unit direction field at the cells' points, bilinear over sign-aligned corners; zero where it vanishes. */
inline void sample_direction(__global const float* field, bilinear_cells c, float8* vx, float8* vy) {
  float8 ax, ay, bx, by, dx, dy, ex, ey;
  aligned_corner(field, c.i00, *vx, *vy, &ax, &ay);
  aligned_corner(field, c.i10, *vx, *vy, &bx, &by);
  aligned_corner(field, c.i01, *vx, *vy, &dx, &dy);
  aligned_corner(field, c.i11, *vx, *vy, &ex, &ey);
  const float8 x = mix(mix(ax, bx, c.fx), mix(dx, ex, c.fx), c.fy);
  const float8 y = mix(mix(ay, by, c.fx), mix(dy, ey, c.fx), c.fy);
  const float8 len = sqrt(x * x + y * y);
  const int8 vanishes = len <= 1e-6f;
  *vx = select(x / len, (float8)(0.0f), vanishes);
  *vy = select(y / len, (float8)(0.0f), vanishes);
}

/* Line integral convolution (Cabral & Leedom): the box average of the noise over the streamline through
 * the pixel, traced `steps` steps of `step` pixels each way. The streamline stops at the image border, where
 * the field vanishes, and (-D SHARP_BOUNDARIES) where it would leave its region; noise is sampled
 * bilinearly, with sharp boundaries from the region's own corners only. A work-item traces the
 * streamlines of 8 pixels of a row in lockstep as float8 lanes, each lane stopping on its own, so the
 * tracing is vector arithmetic (PoCL runs a work-item's loop as scalar code). */
__kernel void line_integral_convolution(__global const float* noise, __global const float* field,
                                        __global const uint* labels, int width, int height, int steps, float step,
                                        __global float* lic) {
  const int x = 8 * (int)get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  /* Lanes past the row's end repeat its last pixel and are not written. */
  const int8 column = min(x + (int8)(0, 1, 2, 3, 4, 5, 6, 7), width - 1);
  const int8 own = y * width + column;
  const float8 start_x = convert_float8(column);
  const float8 start_y = (float8)((float)y);
  float8 sum = gather(noise, own);
  float8 count = (float8)(1.0f);
#ifdef SHARP_BOUNDARIES
  const int8 own_label = gather_labels(labels, own);
#endif
  for (int direction = -1; direction <= 1; direction += 2) {
    float8 px = start_x, py = start_y;
    float8 vx = (float)direction * gather(field, 2 * own);
    float8 vy = (float)direction * gather(field, 2 * own + 1);
    int8 active = (int8)(-1);
    for (int k = 0; k < steps; ++k) {
      active &= vx * vx + vy * vy >= 0.25f;
      px += step * vx;
      py += step * vy;
      active &= px >= -0.5f && py >= -0.5f && px <= (float)width - 0.5f && py <= (float)height - 0.5f;
      if (!any(active)) break;
      const bilinear_cells cells = cells_at(width, height, px, py);
#ifdef SHARP_BOUNDARIES
      /* The region's indicator, bilinear over the cell's corners: the streamline stops where it falls under
       * one half, on the marching-squares contour of the label map (diagonal across a step) rather than its
       * pixel staircase. The noise is the bilinear sample over the corners inside the region only, so
       * nothing from across the boundary mixes in. */
      const float8 w00 = select((float8)(0.0f), (1.0f - cells.fx) * (1.0f - cells.fy), gather_labels(labels, cells.i00) == own_label);
      const float8 w10 = select((float8)(0.0f), cells.fx * (1.0f - cells.fy), gather_labels(labels, cells.i10) == own_label);
      const float8 w01 = select((float8)(0.0f), (1.0f - cells.fx) * cells.fy, gather_labels(labels, cells.i01) == own_label);
      const float8 w11 = select((float8)(0.0f), cells.fx * cells.fy, gather_labels(labels, cells.i11) == own_label);
      const float8 inside = w00 + w10 + w01 + w11;
      active &= inside >= 0.5f;
      const float8 value = (w00 * gather(noise, cells.i00) + w10 * gather(noise, cells.i10) + w01 * gather(noise, cells.i01) +
                            w11 * gather(noise, cells.i11)) / fmax(inside, 1e-6f);
#else
      const float8 value = sample_scalar(noise, cells);
#endif
      sum += select((float8)(0.0f), value, active);
      count += select((float8)(0.0f), (float8)(1.0f), active);
      float8 nx = vx, ny = vy;
      sample_direction(field, cells, &nx, &ny);
      vx = select(vx, nx, active);
      vy = select(vy, ny, active);
    }
  }
  float out[8];
  vstore8(sum / count, 0, out);
  for (int lane = 0; lane < min(8, width - x); ++lane) lic[y * width + x + lane] = out[lane];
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
 * blends from the paper's own tone (0) to the photo's (1). Both blurs are of images reduced by `reduction` (gradient.cl: reduce_box). */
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
