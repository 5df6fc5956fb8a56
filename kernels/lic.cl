/* Line integral convolution over a direction field, 8 pixels of a row per work-item (lanes.h). */

inline int8 gather_labels(__global const uint* labels, int8 index) {
  return (int8)(labels[index.s0], labels[index.s1], labels[index.s2], labels[index.s3], labels[index.s4],
                labels[index.s5], labels[index.s6], labels[index.s7]);
}

/* The corner's direction with its sign turned to agree with `previous`: a direction and its negation are the
 * same stroke, and averaging them raw would cancel. */
inline void align_corner(float8 previous_x, float8 previous_y, float8* x, float8* y) {
  const int8 flip = *x * previous_x + *y * previous_y < 0.0f;
  *x = select(*x, -*x, flip);
  *y = select(*y, -*y, flip);
}

/* The unit direction field (x at 2 i and y at 2 i + 1 of the interleaved field) at the cells' points,
 * bilinear over sign-aligned corners; zero where it vanishes. */
inline void sample_direction(__global const float* field, bilinear_cells c, float8* vx, float8* vy) {
  float8 ax, ay, bx, by, dx, dy, ex, ey;
  gather_vector_pairs(field, c.i00, c.paired, &ax, &ay, &bx, &by);
  gather_vector_pairs(field, c.i01, c.paired, &dx, &dy, &ex, &ey);
  align_corner(*vx, *vy, &ax, &ay);
  align_corner(*vx, *vy, &bx, &by);
  align_corner(*vx, *vy, &dx, &dy);
  align_corner(*vx, *vy, &ex, &ey);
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
