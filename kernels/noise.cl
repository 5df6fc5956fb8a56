/* Bold noise (pastel paper §4.1-4.2): each kept dart becomes an oriented rectangle with a coordinated colour
 * on one of LAYERS layers, deposited by a gather so the result never depends on scheduling.
 * Darts are binned in cells of `cell` pixels, at least the largest reach (darts.cl). */

/* Stochastic colour coordination (eqs. 2-3): with probability `strength`, one γ per dart turns every channel
 * c_k with γ <= c_k into 1 (lighter; E = 2c - c²), or with `darker` every channel with γ >= c_k into 0
 * (E = c²). The dart then goes to a layer by the saturation of its final colour: LAYERS equal bands of
 * saturation, the most saturated band on top unless `saturated_below`. colour[k] = (r, g, b, layer).
 * `monochrome` samples the luminance instead of the colour (charcoal). The three choices are arguments, not
 * defines: they cost nothing per dart, and a program per combination cost a compilation each. */
__kernel void coordinate_colors(__global const uint* dart_ids, __global const float4* shape, uint count,
                                __global const float4* rgb, int width, uint seed, float strength,
                                int monochrome, int darker, int saturated_below, __global float4* color) {
  const uint k = get_global_id(0);
  if (k >= count) return;
  const uint id = dart_ids[k];
  const float2 p = shape[k].xy;
  float3 c = rgb[(int)p.y * width + (int)p.x].xyz;
  if (monochrome) c = (float3)(0.299f * c.x + 0.587f * c.y + 0.114f * c.z);
  if (pastel_uniform(seed, PASTEL_STREAM_DART_COORDINATE, id) < strength) {
    const float gamma = pastel_uniform(seed, PASTEL_STREAM_DART_GAMMA, id);
    if (darker)
      c = select(c, (float3)(0.0f), (int3)(gamma >= c.x, gamma >= c.y, gamma >= c.z) * -1);
    else
      c = select(c, (float3)(1.0f), (int3)(gamma <= c.x, gamma <= c.y, gamma <= c.z) * -1);
  }
  const float hi = fmax(c.x, fmax(c.y, c.z));
  const float lo = fmin(c.x, fmin(c.y, c.z));
  const float saturation = hi > 0.0f ? (hi - lo) / hi : 0.0f;
  int layer = min((int)(saturation * (float)LAYERS), LAYERS - 1);
  if (saturated_below) layer = LAYERS - 1 - layer;
  color[k] = (float4)(c, (float)layer);
}

/* The area of each unit pixel square whose centre is at distance `distance` (>= 0) from the mid-line of a slab of
 * half width `half_width`, the slab's normal having components a >= b >= 0 (|cs|, |sn| in some order). The
 * square's projection on the normal, X, is the sum of two uniform variables of widths a and b: its CDF F is
 * linear on |t| <= (a - b) / 2, quadratic out to (a + b) / 2, and the slab holds F(hw - d) - F(-hw - d) =
 * F(hw - d) + F(hw + d) - 1 of the square, exactly. */
inline float8 slab_coverage(float8 distance, float half_width, float a, float b) {
  const float inner = 0.5f * (a - b), outer = 0.5f * (a + b);
  const float inverse_a = 1.0f / a, inverse_two_ab = 0.5f / (a * b);  /* b = 0 leaves no quadratic part */
  float8 cdf[2];
  const float8 t[2] = {half_width - distance, half_width + distance};
  for (int e = 0; e < 2; ++e) {
    const float8 s = fabs(t[e]);
    const float8 tail = outer - s;
    const float8 from_middle = select(select(0.5f - tail * tail * inverse_two_ab, (float8)(0.5f), s >= outer),
                               s * inverse_a, s <= inner);
    cdf[e] = 0.5f + copysign(from_middle, t[e]);
  }
  return cdf[0] + cdf[1] - 1.0f;
}

/* reaches[c]: the largest reach of the darts centred in cell c (0 for none), so that a block skips the cells
 * none of whose darts reach it without reading their darts. */
__kernel void cell_reaches(__global const uint2* cell_ranges, __global const float4* size, int cells,
                           __global float* reaches) {
  const int c = get_global_id(0);
  if (c >= cells) return;
  const uint2 range = cell_ranges[c];
  float largest = 0.0f;
  for (uint k = range.x; k < range.y; ++k) largest = fmax(largest, size[k].z);
  reaches[c] = largest;
}

/* noise[layer * pixels + i] = (d c, d): d = min(1, Σδ), c = Σδc / Σδ, premultiplied for the thick filter.
 * A work-item takes a block of 8 neighbouring pixels in each of STRIP_ROWS rows, each row's as float8 lanes: a
 * dart is tested once against the block (its centre against its cell's largest reach, then its own), then
 * against each row, and then for the row's 8 pixels at once; only the lanes on a dart's edge take a partial
 * coverage. Each lane sums the darts in the order a single pixel's gather would. The rows share each cell's
 * and each dart's tests, which took over a third of the kernel's time with one row a work-item (8 rows:
 * 40 -> 26 ms at 1024x678; 16 spill their sums). */
__kernel void deposit_bold_noise(__global const float4* shape, __global const float4* size,
                                 __global const float4* color, __global const uint2* cell_ranges,
                                 __global const float* cell_reaches, int cell,
                                 int neighbours, int cells_x, int cells_y, int width, int height,
                                 __global float4* noise) {
  const int x = 8 * (int)get_global_id(0);
  const int y = STRIP_ROWS * (int)get_global_id(1);
  if (x >= width || y >= height) return;
  const int rows = min(STRIP_ROWS, height - y);
  float8 density[STRIP_ROWS][LAYERS], red[STRIP_ROWS][LAYERS], green[STRIP_ROWS][LAYERS], blue[STRIP_ROWS][LAYERS];
  for (int r = 0; r < STRIP_ROWS; ++r)
    for (int l = 0; l < LAYERS; ++l) density[r][l] = red[r][l] = green[r][l] = blue[r][l] = (float8)(0.0f);
  const float8 centre_x = (float8)((float)x) + (float8)(0.5f, 1.5f, 2.5f, 3.5f, 4.5f, 5.5f, 6.5f, 7.5f);
  const int last = min(x + 7, width - 1);
  const float first_centre = (float)x + 0.5f;
  const float last_centre = (float)last + 0.5f;
  const float top_centre = (float)y + 0.5f;
  const float bottom_centre = (float)(y + rows - 1) + 0.5f;
  /* Only the cells within `neighbours` of the block's can hold a dart that reaches it, and of those only the
   * cells nearer the block than their largest reach: every dart centred in a cell is at least as far from the
   * block as the cell's square is (the margin covers rounding). Where small darts lie beside large ones, most
   * cells are skipped whole; a skipped dart would have been culled below, so the sums are the same. */
  for (int ny = max(y / cell - neighbours, 0); ny <= min((y + rows - 1) / cell + neighbours, cells_y - 1); ++ny) {
    const float gap_y =
        fmax(0.0f, fmax((float)(ny * cell) - bottom_centre, top_centre - (float)((ny + 1) * cell)));
    for (int nx = max(x / cell - neighbours, 0); nx <= min(last / cell + neighbours, cells_x - 1); ++nx) {
      const float gap_x =
          fmax(0.0f, fmax((float)(nx * cell) - last_centre, first_centre - (float)((nx + 1) * cell)));
      const float cell_reach = cell_reaches[ny * cells_x + nx];
      const float margin_reach = cell_reach + 0.01f;
      if (gap_x * gap_x + gap_y * gap_y > margin_reach * margin_reach) continue;
      const float cell_reach_squared = cell_reach * cell_reach;
      const uint2 range = cell_ranges[ny * cells_x + nx];
      for (uint k = range.x; k < range.y; ++k) {
        const float4 s = shape[k];
        const float nearest_x = s.x - clamp(s.x, first_centre, last_centre);
        const float nearest_y = s.y - clamp(s.y, top_centre, bottom_centre);
        const float distance_squared = nearest_x * nearest_x + nearest_y * nearest_y;
        if (distance_squared > cell_reach_squared) continue;
        const float4 z = size[k];
        const float reach_squared = z.z * z.z;
        if (distance_squared > reach_squared) continue;
        const float cs = s.z;
        const float sn = s.w;
        const float a = fmax(fabs(cs), fabs(sn)), b = fmin(fabs(cs), fabs(sn));
        const float8 qx = centre_x - s.x;
        const float4 c = color[k];
        const int layer = (int)c.w;
#pragma unroll
        for (int r = 0; r < STRIP_ROWS; ++r) {
          const float qy = top_centre + (float)r - s.y;
          if (r >= rows || nearest_x * nearest_x + qy * qy > reach_squared) continue;
          const float8 u = fabs(qx * cs + qy * sn);
          const float8 v = fabs(-qx * sn + qy * cs);
          /* Half the pixel diagonal decides between "all in", "all out" and a partial coverage. A lane beyond
           * the dart's reach overlaps it nowhere; diagonally past a corner it is still inside both slabs'
           * margins, and the reach keeps their product's remainder off it. */
          const float margin = 0.70710678f;
          const int8 touches = (u < z.x + margin) & (v < z.y + margin) & (qx * qx + qy * qy <= reach_squared);
          if (!any(touches)) continue;
          const int8 inside = (u <= z.x - margin) & (v <= z.y - margin);
          float8 delta = select((float8)(0.0f), (float8)(1.0f), inside);
          const int8 partial = touches & ~inside;
          if (any(partial)) {
            /* The rectangle is the intersection of two slabs, along and across, and a partial lane is covered
             * by the product of the two slabs' coverages: exact where one slab cuts the pixel (along the
             * dart's sides or its ends), and at a corner, where both do, off by at most 0.025 of the pixel for
             * a dart at least 1 px long and wide (every stroke is), by 1e-4 on average. The exact clip of the corner
             * lanes took 43% of the kernel's time, for an error that the thick filter's box then averages
             * over hundreds of pixels. */
            delta = select(delta, slab_coverage(u, z.x, a, b) * slab_coverage(v, z.y, a, b), partial);
          }
          density[r][layer] += delta;
          red[r][layer] += delta * c.x;
          green[r][layer] += delta * c.y;
          blue[r][layer] += delta * c.z;
        }
      }
    }
  }
  const int pixels = width * height;
  for (int r = 0; r < rows; ++r) {
    for (int l = 0; l < LAYERS; ++l) {
      float d[8], cr[8], cg[8], cb[8];
      vstore8(density[r][l], 0, d);
      vstore8(red[r][l], 0, cr);
      vstore8(green[r][l], 0, cg);
      vstore8(blue[r][l], 0, cb);
      for (int lane = 0; lane <= last - x; ++lane) {
        const float covered = fmin(1.0f, d[lane]);
        const float3 colour = d[lane] > 0.0f ? (float3)(cr[lane], cg[lane], cb[lane]) / d[lane] : (float3)(0.0f);
        noise[l * pixels + (y + r) * width + x + lane] = (float4)(covered * colour, covered);
      }
    }
  }
}
