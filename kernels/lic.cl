/* Line integral convolution over a direction field, 8 pixels of a row per work-item (lanes.h). */

/* What a streamline step reads of a pixel, together: its direction (x, y), its noise and (-D SHARP_BOUNDARIES)
 * its label's bits. */
__kernel void lic_samples(__global const float* noise, __global const float2* field, __global const uint* labels,
                          int pixels, __global float4* samples) {
  const int i = get_global_id(0);
  if (i >= pixels) return;
#ifdef SHARP_BOUNDARIES
  const float label = as_float(labels[i]);
#else
  const float label = 0.0f;
#endif
  samples[i] = (float4)(field[i], noise[i], label);
}

/* The samples of a cell row's two corners (`index` and the pixel right of it), side by side in memory (a
 * one-pixel-wide image has the same pixel for both). */
typedef struct {
  float8 x, y, noise, label;
} corner_samples;

inline void gather_corner_pair(__global const float4* samples, int8 index, int paired, corner_samples* left,
                               corner_samples* right) {
  const int step = paired ? 1 : 0;
  float8 p[8];
  p[0] = (float8)(samples[index.s0], samples[index.s0 + step]);
  p[1] = (float8)(samples[index.s1], samples[index.s1 + step]);
  p[2] = (float8)(samples[index.s2], samples[index.s2 + step]);
  p[3] = (float8)(samples[index.s3], samples[index.s3 + step]);
  p[4] = (float8)(samples[index.s4], samples[index.s4 + step]);
  p[5] = (float8)(samples[index.s5], samples[index.s5 + step]);
  p[6] = (float8)(samples[index.s6], samples[index.s6 + step]);
  p[7] = (float8)(samples[index.s7], samples[index.s7 + step]);
  left->x = (float8)(p[0].s0, p[1].s0, p[2].s0, p[3].s0, p[4].s0, p[5].s0, p[6].s0, p[7].s0);
  left->y = (float8)(p[0].s1, p[1].s1, p[2].s1, p[3].s1, p[4].s1, p[5].s1, p[6].s1, p[7].s1);
  left->noise = (float8)(p[0].s2, p[1].s2, p[2].s2, p[3].s2, p[4].s2, p[5].s2, p[6].s2, p[7].s2);
  left->label = (float8)(p[0].s3, p[1].s3, p[2].s3, p[3].s3, p[4].s3, p[5].s3, p[6].s3, p[7].s3);
  right->x = (float8)(p[0].s4, p[1].s4, p[2].s4, p[3].s4, p[4].s4, p[5].s4, p[6].s4, p[7].s4);
  right->y = (float8)(p[0].s5, p[1].s5, p[2].s5, p[3].s5, p[4].s5, p[5].s5, p[6].s5, p[7].s5);
  right->noise = (float8)(p[0].s6, p[1].s6, p[2].s6, p[3].s6, p[4].s6, p[5].s6, p[6].s6, p[7].s6);
  right->label = (float8)(p[0].s7, p[1].s7, p[2].s7, p[3].s7, p[4].s7, p[5].s7, p[6].s7, p[7].s7);
}

/* The corner's direction with its sign turned to agree with `previous`: a direction and its negation are the
 * same stroke, and averaging them raw would cancel. */
inline void align_corner(float8 previous_x, float8 previous_y, float8* x, float8* y) {
  const int8 flip = *x * previous_x + *y * previous_y < 0.0f;
  *x = select(*x, -*x, flip);
  *y = select(*y, -*y, flip);
}

/* The unit direction at the cells' points, bilinear over sign-aligned corners; zero where it vanishes. */
inline void sample_direction(corner_samples a, corner_samples b, corner_samples d, corner_samples e, float8 fx,
                             float8 fy, float8* vx, float8* vy) {
  align_corner(*vx, *vy, &a.x, &a.y);
  align_corner(*vx, *vy, &b.x, &b.y);
  align_corner(*vx, *vy, &d.x, &d.y);
  align_corner(*vx, *vy, &e.x, &e.y);
  const float8 x = mix(mix(a.x, b.x, fx), mix(d.x, e.x, fx), fy);
  const float8 y = mix(mix(a.y, b.y, fx), mix(d.y, e.y, fx), fy);
  const float8 len = sqrt(x * x + y * y);
  const int8 vanishes = len <= 1e-6f;
  *vx = select(x / len, (float8)(0.0f), vanishes);
  *vy = select(y / len, (float8)(0.0f), vanishes);
}

/* One half of a streamline in the making: where it is (px, py), the way it goes (vx, vy), the lanes still
 * tracing, and the noise it has summed over how many samples. */
typedef struct {
  float8 px, py, vx, vy;
  int8 active;
  float8 sum, count;
} streamline;

/* One step of `s` of `step` pixels: false, and nothing summed, once no lane is tracing. A lane stops where
 * its direction vanishes, at the image border and (-D SHARP_BOUNDARIES) where it would leave the region
 * `own_label`. */
inline bool advance_streamline(__global const float4* samples, int width, int height, float step, int8 own_label,
                               streamline* s) {
  s->active &= s->vx * s->vx + s->vy * s->vy >= 0.25f;
  s->px += step * s->vx;
  s->py += step * s->vy;
  s->active &= s->px >= -0.5f && s->py >= -0.5f && s->px <= (float)width - 0.5f && s->py <= (float)height - 0.5f;
  if (!any(s->active)) return false;
  const bilinear_cells cells = cells_at(width, height, s->px, s->py);
  corner_samples c00, c10, c01, c11;
  gather_corner_pair(samples, cells.i00, cells.paired, &c00, &c10);
  gather_corner_pair(samples, cells.i01, cells.paired, &c01, &c11);
#ifdef SHARP_BOUNDARIES
  /* The region's indicator, bilinear over the cell's corners: the streamline stops where it falls under
   * one half, on the marching-squares contour of the label map (diagonal across a step) rather than its
   * pixel staircase. The noise is the bilinear sample over the corners inside the region only, so
   * nothing from across the boundary mixes in. */
  const float8 w00 = select((float8)(0.0f), (1.0f - cells.fx) * (1.0f - cells.fy), as_int8(c00.label) == own_label);
  const float8 w10 = select((float8)(0.0f), cells.fx * (1.0f - cells.fy), as_int8(c10.label) == own_label);
  const float8 w01 = select((float8)(0.0f), (1.0f - cells.fx) * cells.fy, as_int8(c01.label) == own_label);
  const float8 w11 = select((float8)(0.0f), cells.fx * cells.fy, as_int8(c11.label) == own_label);
  const float8 inside = w00 + w10 + w01 + w11;
  s->active &= inside >= 0.5f;
  const float8 value = (w00 * c00.noise + w10 * c10.noise + w01 * c01.noise + w11 * c11.noise) / fmax(inside, 1e-6f);
#else
  const float8 value = mix(mix(c00.noise, c10.noise, cells.fx), mix(c01.noise, c11.noise, cells.fx), cells.fy);
#endif
  s->sum += select((float8)(0.0f), value, s->active);
  s->count += select((float8)(0.0f), (float8)(1.0f), s->active);
  float8 nx = s->vx, ny = s->vy;
  sample_direction(c00, c10, c01, c11, cells.fx, cells.fy, &nx, &ny);
  s->vx = select(s->vx, nx, s->active);
  s->vy = select(s->vy, ny, s->active);
  return true;
}

/* Line integral convolution (Cabral & Leedom): the box average of the noise over the streamline through
 * the pixel, traced `steps` steps of `step` pixels each way. The streamline stops at the image border, where
 * the field vanishes, and (-D SHARP_BOUNDARIES) where it would leave its region; noise is sampled
 * bilinearly, with sharp boundaries from the region's own corners only. A work-item traces the
 * streamlines of 8 pixels of a row in lockstep as float8 lanes, each lane stopping on its own, so the
 * tracing is vector arithmetic (PoCL runs a work-item's loop as scalar code). A step reads its cell's four
 * corners, direction, noise and label, from one buffer, `samples` (lic_samples): four 4-value loads a lane,
 * each corner's values in one cache line, where the noise and the field were two buffers (as many loads, two
 * lines a corner) and the labels a third (4 more loads); the pencil's LIC is 18% faster. Unless
 * `everywhere`, a work-item whose 8 pixels are all 0 in `only_where` writes 0 and traces nothing. */
__kernel void line_integral_convolution(__global const float4* samples, __global const float* only_where,
                                        int everywhere, int width, int height, int steps, float step,
                                        __global float* lic) {
  const int x = 8 * (int)get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  /* Lanes past the row's end repeat its last pixel and are not written. */
  const int8 column = min(x + (int8)(0, 1, 2, 3, 4, 5, 6, 7), width - 1);
  const int8 own = y * width + column;
  if (!everywhere) {
    float wanted[8];
    for (int lane = 0; lane < 8; ++lane) wanted[lane] = only_where[y * width + min(x + lane, width - 1)];
    if (all(vload8(0, wanted) == 0.0f)) {
      for (int lane = 0; lane < min(8, width - x); ++lane) lic[y * width + x + lane] = 0.0f;
      return;
    }
  }
  const float8 start_x = convert_float8(column);
  const float8 start_y = (float8)((float)y);
  corner_samples centre, unused;
  gather_corner_pair(samples, own, 0, &centre, &unused);
#ifdef SHARP_BOUNDARIES
  const int8 own_label = as_int8(centre.label);
#else
  const int8 own_label = (int8)(0);
#endif
  /* The two halves of the streamline are traced together, a step of each in turn: each step waits on the
   * last one's direction (a square root and a division), and two independent chains keep the core busy
   * where one left it waiting (the pencil's LIC 30% faster). */
  streamline back = {start_x, start_y, -centre.x, -centre.y, (int8)(-1), (float8)(0.0f), (float8)(0.0f)};
  streamline fore = {start_x, start_y, centre.x, centre.y, (int8)(-1), (float8)(0.0f), (float8)(0.0f)};
  bool tracing_back = true, tracing_fore = true;
  for (int k = 0; k < steps && (tracing_back || tracing_fore); ++k) {
    if (tracing_back) tracing_back = advance_streamline(samples, width, height, step, own_label, &back);
    if (tracing_fore) tracing_fore = advance_streamline(samples, width, height, step, own_label, &fore);
  }
  const float8 sum = centre.noise + back.sum + fore.sum;
  const float8 count = 1.0f + back.count + fore.count;
  float out[8];
  vstore8(sum / count, 0, out);
  for (int lane = 0; lane < min(8, width - x); ++lane) lic[y * width + x + lane] = out[lane];
}
