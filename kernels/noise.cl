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

/* The mean of clamp(s, -b, b) for s running evenly from y0 to y1: a weighted mean of the parts below, inside and
 * above [-b, b], so a short run needs no division by its length. */
inline float8 clamped_mean(float8 y0, float8 y1, float b) {
  const float8 lo = fmin(y0, y1);
  const float8 hi = fmax(y0, y1);
  const float8 below = fmin(hi, -b) - fmin(lo, -b);
  const float8 above = fmax(hi, b) - fmax(lo, b);
  const float8 m0 = clamp(lo, -b, b);
  const float8 m1 = clamp(hi, -b, b);
  const float8 inside = m1 - m0;
  const float8 total = below + inside + above;
  const int8 point = total <= 0.0f;
  return select((b * (above - below) + 0.5f * (m0 + m1) * inside) / select(total, (float8)(1.0f), point), m0, point);
}

/* One end of the v-range k v in [p, p + 1], p = offset - u rate, of one of the pixel square's slabs: `side` is
 * min(0, 1 / k) for the lower end, max(0, 1 / k) for the upper. */
inline float8 slab_end(float8 u, float8 offset, float rate, float inverse, float side) {
  return (offset - u * rate) * inverse + side;
}

/* Area of each unit pixel square with corner (corner_x[lane], corner_y) inside the rectangle |u| <= hl,
 * |v| <= hw of a dart centred at c with axis (cs, sn), for 8 pixels at once: the integral over u in [-hl, hl]
 * of the length of [-hw, hw] inside the square's cross-section [l(u), h(u)], which is C(h) - C(l) with
 * C = clamp(., -hw, hw). Between the u of consecutive square corners l and h are linear, each an end of one
 * of the square's slabs 0 <= X <= 1, 0 <= Y <= 1 (X = u cs - v sn - qx, Y = u sn + v cs - qy, the offset from
 * the pixel's corner), so each piece is exact (clamped_mean). The lanes' squares are translates of one
 * another: which slab bounds a piece is the same for all, read once on the square at the origin, in the
 * piece's middle, so an edge nearly along u (its slab divides by nearly zero) is never evaluated at its own
 * ends. Continuous in every input, and no branch depends on the lane. */
float8 strip_rectangle_overlap(float8 corner_x, float corner_y, float2 c, float cs, float sn, float hl, float hw) {
  const float8 qx = corner_x - c.x;
  const float qy = corner_y - c.y;
  const float8 origin = qx * cs + qy * sn;
  /* The corners' u are origin + {0, cs, sn, cs + sn}, in the same order for every lane. */
  const float low_pair = fmin(0.0f, cs), high_pair = fmax(0.0f, cs);
  const float low_other = fmin(sn, cs + sn), high_other = fmax(sn, cs + sn);
  const float middle_a = fmax(low_pair, low_other), middle_b = fmin(high_pair, high_other);
  const float offsets[4] = {fmin(low_pair, low_other), fmin(middle_a, middle_b), fmax(middle_a, middle_b),
                            fmax(high_pair, high_other)};
  /* Slab 0 is X: k v in [p, p + 1] with k = -sn, p = qx - u cs; slab 1 is Y: k = cs, p = qy - u sn. A slab with
   * k = 0 does not bound v: its ends are taken as -1e30 and 1e30, so it is never the bounding one. */
  const float8 offset[2] = {qx, (float8)(qy)};
  const float rate[2] = {cs, sn};
  const float inverse[2] = {sn == 0.0f ? 0.0f : -1.0f / sn, cs == 0.0f ? 0.0f : 1.0f / cs};
  const float low_side[2] = {fmin(0.0f, inverse[0]), fmin(0.0f, inverse[1])};
  const float high_side[2] = {fmax(0.0f, inverse[0]), fmax(0.0f, inverse[1])};
  float8 area = (float8)(0.0f);
  float8 start = clamp(origin + offsets[0], -hl, hl);
  for (int piece = 0; piece < 3; ++piece) {
    const float8 end = clamp(origin + offsets[piece + 1], -hl, hl);
    /* The slab ends at the piece's middle on the square at the origin (q = 0). */
    const float middle = 0.5f * (offsets[piece] + offsets[piece + 1]);
    float low_at[2], high_at[2];
    for (int k = 0; k < 2; ++k) {
      const bool bounds = inverse[k] != 0.0f;
      low_at[k] = bounds ? -middle * rate[k] * inverse[k] + low_side[k] : -1e30f;
      high_at[k] = bounds ? -middle * rate[k] * inverse[k] + high_side[k] : 1e30f;
    }
    const int l = low_at[0] > low_at[1] ? 0 : 1;
    const int h = high_at[0] < high_at[1] ? 0 : 1;
    const float8 low = clamped_mean(slab_end(start, offset[l], rate[l], inverse[l], low_side[l]),
                                    slab_end(end, offset[l], rate[l], inverse[l], low_side[l]), hw);
    const float8 high = clamped_mean(slab_end(start, offset[h], rate[h], inverse[h], high_side[h]),
                                     slab_end(end, offset[h], rate[h], inverse[h], high_side[h]), hw);
    area += (end - start) * (high - low);
    start = end;
  }
  return clamp(area, 0.0f, 1.0f);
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

/* reaches[c]: the largest reach of the darts centred in cell c (0 for none), so that a strip skips the cells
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
 * A work-item takes 8 neighbouring pixels of a row as float8 lanes: a dart is tested once against the strip
 * (its centre against its cell's largest reach, then its own) and then for all 8 pixels at once; only the lanes on a
 * dart's edge take the exact overlap. Each lane sums the darts in the order a single pixel's gather would. */
__kernel void deposit_bold_noise(__global const float4* shape, __global const float4* size,
                                 __global const float4* color, __global const uint2* cell_ranges,
                                 __global const float* cell_reaches, int cell,
                                 int neighbours, int cells_x, int cells_y, int width, int height,
                                 __global float4* noise) {
  const int x = 8 * (int)get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  float8 density[LAYERS], red[LAYERS], green[LAYERS], blue[LAYERS];
  for (int l = 0; l < LAYERS; ++l) density[l] = red[l] = green[l] = blue[l] = (float8)(0.0f);
  const float8 centre_x = (float8)((float)x) + (float8)(0.5f, 1.5f, 2.5f, 3.5f, 4.5f, 5.5f, 6.5f, 7.5f);
  const float centre_y = (float)y + 0.5f;
  const int last = min(x + 7, width - 1);
  const float first_centre = (float)x + 0.5f;
  const float last_centre = (float)last + 0.5f;
  /* Only the cells within `neighbours` of the strip's can hold a dart that reaches it, and of those only the
   * cells nearer the strip than their largest reach: every dart centred in a cell is at least as far from the
   * strip as the cell's square is (the margin covers rounding). Where small darts lie beside large ones, most
   * cells are skipped whole; a skipped dart would have been culled below, so the sums are the same. */
  const int cy = y / cell;
  for (int ny = max(cy - neighbours, 0); ny <= min(cy + neighbours, cells_y - 1); ++ny) {
    const float gap_y = fmax(0.0f, fmax((float)(ny * cell) - centre_y, centre_y - (float)((ny + 1) * cell)));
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
        const float qy = centre_y - s.y;
        const float nearest_x = s.x - clamp(s.x, first_centre, last_centre);
        const float distance_squared = nearest_x * nearest_x + qy * qy;
        if (distance_squared > cell_reach_squared) continue;
        const float4 z = size[k];
        if (distance_squared > z.z * z.z) continue;
        const float cs = s.z;
        const float sn = s.w;
        const float8 qx = centre_x - s.x;
        const float8 u = fabs(qx * cs + qy * sn);
        const float8 v = fabs(-qx * sn + qy * cs);
        /* Half the pixel diagonal decides between "all in", "all out" and an exact clip. */
        const float margin = 0.70710678f;
        const int8 touches = (u < z.x + margin) & (v < z.y + margin);
        if (!any(touches)) continue;
        const int8 inside = (u <= z.x - margin) & (v <= z.y - margin);
        float8 delta = select((float8)(0.0f), (float8)(1.0f), inside);
        const int8 partial = touches & ~inside;
        if (any(partial)) {
          /* The rectangle is the intersection of two slabs, along and across: a lane that only one of them cuts
           * (along its sides or its ends, not at a corner) is covered by the product of the two slabs'
           * coverages, exactly; a corner lane takes the exact clip (which took 58% of the kernel's time: long
           * darts have few corner lanes, the smallest mostly corners). */
          const float a = fmax(fabs(cs), fabs(sn)), b = fmin(fabs(cs), fabs(sn));
          const float8 along = slab_coverage(u, z.x, a, b);
          const float8 across = slab_coverage(v, z.y, a, b);
          const int8 corner = partial & (along > 0.0f) & (along < 1.0f) & (across > 0.0f) & (across < 1.0f);
          delta = select(delta, along * across, partial);
          if (any(corner))
            delta = select(delta, strip_rectangle_overlap(centre_x - 0.5f, (float)y, s.xy, cs, sn, z.x, z.y), corner);
        }
        const float4 c = color[k];
        const int layer = (int)c.w;
        density[layer] += delta;
        red[layer] += delta * c.x;
        green[layer] += delta * c.y;
        blue[layer] += delta * c.z;
      }
    }
  }
  const int pixels = width * height;
  for (int l = 0; l < LAYERS; ++l) {
    float d[8], r[8], g[8], b[8];
    vstore8(density[l], 0, d);
    vstore8(red[l], 0, r);
    vstore8(green[l], 0, g);
    vstore8(blue[l], 0, b);
    for (int lane = 0; lane <= last - x; ++lane) {
      const float covered = fmin(1.0f, d[lane]);
      const float3 c = d[lane] > 0.0f ? (float3)(r[lane], g[lane], b[lane]) / d[lane] : (float3)(0.0f);
      noise[l * pixels + y * width + x + lane] = (float4)(covered * c, covered);
    }
  }
}
