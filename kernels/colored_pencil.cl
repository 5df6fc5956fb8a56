/* Colored pencil (Yamamoto, Mao & Imamiya): the exhaustive search for each region's best pair of pencils,
 * the per-pixel densities, and the Kubelka-Munk composite of the two stroke layers over the paper.
 *
 * palette[c] = sRGB of pencil c. A candidate is (region, first, second, transparency); its gamut has the
 * paper (white, as the paper assumes) and the two pencils as primaries and their KM overlap (unit thickness
 * each) as the fourth. Pixels map onto the gamut as they are (their XYZ projected along Y x S), or, where the
 * host fits the gamut, after the sRGB cube's luminance and separation ranges are moved linearly into the
 * gamut's: the mapping's source and target ranges come with the gamut. */

inline pastel_vec3 rgb_of(float4 c) { return pastel_vec3_make(c.x, c.y, c.z); }

/* A gamut as the host lays it out, 11 float4: the primaries g0, g1, g2, g12 (XYZ) and the separation axis;
 * the mapping's source and target ranges (y_lo, y_hi, s_lo, s_hi); the primaries in CIELAB. What depends
 * on the gamut alone is computed once on the host, not per candidate or per pixel. */
#define GAMUT_FLOATS 44

/* The 8 lanes' vectors of three consecutive floats from lane-chosen places. */
inline pastel_vec3_x8 gather_vec3(__global const float* values, int8 index) {
  return pastel_vec3_make_x8(gather(values, index), gather(values, index + 1), gather(values, index + 2));
}

/* The lanes' gamuts from their records' first float (GAMUT_FLOATS apart). */
inline pastel_duotone_x8 gather_duotone(__global const float* gamuts, int8 record) {
  pastel_duotone_x8 g;
  g.g0 = gather_vec3(gamuts, record);
  g.g1 = gather_vec3(gamuts, record + 4);
  g.g2 = gather_vec3(gamuts, record + 8);
  g.g12 = gather_vec3(gamuts, record + 12);
  g.separation = gather_vec3(gamuts, record + 16);
  return g;
}

inline pastel_ranges_x8 gather_ranges(__global const float* values, int8 index) {
  pastel_ranges_x8 ranges;
  ranges.y_lo = gather(values, index);
  ranges.y_hi = gather(values, index + 1);
  ranges.s_lo = gather(values, index + 2);
  ranges.s_hi = gather(values, index + 3);
  return ranges;
}

/* errors[i] = for candidate i, candidates[i] = (region, gamut) with gamut = (first * colours + second)
 * * transparencies + t (the search's list: the pairs its hue costs leave in the running), the weighted mean
 * over the region's `colors` colours (samples[8 (colors * region + k) ..] = X, Y, Z, weight, L, a, b, 0) of
 * the error of the low-passed drawing (pastel_lowpass_error). A work-item scores 8 candidates as float8
 * lanes, each with its own gamut and region (PoCL vectorized none of the scalar kernel's colour maths, which
 * took 4.7 times as long); a lane past the count repeats the last candidate and stores nothing. The count is
 * an argument, not a define: it follows from the photo, and as a define it built a program of its own, which
 * no cold start could build ahead. */
__kernel void pair_errors(__global const float* samples, int colors, __global const uint2* candidates, int count,
                          __global const float* pair_gamuts, float variance_weight, __global float* errors) {
  const int first = 8 * (int)get_global_id(0);
  if (first >= count) return;
  const int lanes = min(8, count - first);
  int region[8], gamut[8];
  for (int lane = 0; lane < 8; ++lane) {
    const uint2 candidate = candidates[first + min(lane, lanes - 1)];
    region[lane] = (int)candidate.x;
    gamut[lane] = (int)candidate.y;
  }
  const int8 record = GAMUT_FLOATS * vload8(0, gamut);
  const pastel_duotone_x8 g = gather_duotone(pair_gamuts, record);
  const pastel_ranges_x8 source = gather_ranges(pair_gamuts, record + 20);
  const pastel_ranges_x8 target = gather_ranges(pair_gamuts, record + 24);
  pastel_duotone_lab_x8 lab;
  lab.l0 = gather_vec3(pair_gamuts, record + 28);
  lab.l1 = gather_vec3(pair_gamuts, record + 32);
  lab.l2 = gather_vec3(pair_gamuts, record + 36);
  lab.l12 = gather_vec3(pair_gamuts, record + 40);
  const int8 region_samples = 8 * colors * vload8(0, region);
  float8 error = 0.0f, weight = 0.0f;
  for (int k = 0; k < colors; ++k) {
    const int8 sample = region_samples + 8 * k;
    const float8 sample_weight = gather(samples, sample + 3);
    float8 a1, a2;
    pastel_map_to_gamut_x8(g, source, target, gather_vec3(samples, sample), &a1, &a2);
    error += sample_weight *
             pastel_lowpass_error_x8(g, lab, a1, a2, gather_vec3(samples, sample + 4), variance_weight);
    weight += sample_weight;
  }
  const float8 mean = weight > 0.0f ? error / weight : 0.0f;
  if (lanes == 8) {
    vstore8(mean, 0, errors + first);
  } else {
    float values[8];
    vstore8(mean, 0, values);
    for (int lane = 0; lane < lanes; ++lane) errors[first + lane] = values[lane];
  }
}

/* gamuts[GAMUT_FLOATS r ..] = the region's winning gamut in the search's order and pairs[r].w = 1 when its
 * bottom pencil is the gamut's second colour. tone = 1 - density per layer, what the white-noise stage
 * reads: white where no pigment goes. 8 pixels a work-item as float8 lanes, each with its region's gamut
 * (the scalar kernel ran its colour maths unvectorized, as the search's had). */
__kernel void pencil_densities(__global const float4* rgb, __global const uint* labels, int count,
                               __global const float* gamuts, __global const float4* pairs,
                               __global float* tone_bottom, __global float* tone_top) {
  const int first = 8 * (int)get_global_id(0);
  if (first >= count) return;
  const int lanes = min(8, count - first);
  float red[8], green[8], blue[8], swapped[8];
  int record[8];
  for (int lane = 0; lane < 8; ++lane) {
    const int i = first + min(lane, lanes - 1);
    const float4 c = rgb[i];
    red[lane] = c.x;
    green[lane] = c.y;
    blue[lane] = c.z;
    const uint region = labels[i];
    record[lane] = GAMUT_FLOATS * (int)region;
    swapped[lane] = pairs[region].w;
  }
  const int8 at = vload8(0, record);
  const pastel_duotone_x8 g = gather_duotone(gamuts, at);
  const pastel_vec3_x8 xyz =
      pastel_srgb_to_xyz_x8(pastel_vec3_make_x8(vload8(0, red), vload8(0, green), vload8(0, blue)));
  float8 a1, a2;
  pastel_map_to_gamut_x8(g, gather_ranges(gamuts, at + 20), gather_ranges(gamuts, at + 24), xyz, &a1, &a2);
  const int8 second_below = vload8(0, swapped) != 0.0f;
  const float8 bottom = 1.0f - (second_below ? a2 : a1);
  const float8 top = 1.0f - (second_below ? a1 : a2);
  if (lanes == 8) {
    vstore8(bottom, 0, tone_bottom + first);
    vstore8(top, 0, tone_top + first);
  } else {
    float values[16];
    vstore8(bottom, 0, values);
    vstore8(top, 1, values);
    for (int lane = 0; lane < lanes; ++lane) {
      tone_bottom[first + lane] = values[lane];
      tone_top[first + lane] = values[8 + lane];
    }
  }
}

/* The binomial 5x5 mix of the primaries (or pigments) of the regions around (x, y) into p, by `region` for
 * every neighbour when it is one (>= 0), else by each neighbour's label; returns the weights' total. */
inline float mix_around(__global const float4* table, __global const uint* labels, int width, int height, int x,
                        int y, int region, float4 p[4]) {
  const float binomial[5] = {1.0f, 4.0f, 6.0f, 4.0f, 1.0f};
  for (int k = 0; k < 4; ++k) p[k] = (float4)(0.0f);
  float total = 0.0f;
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      const int xx = x + dx, yy = y + dy;
      if (xx < 0 || yy < 0 || xx >= width || yy >= height) continue;
      const float w = binomial[dx + 2] * binomial[dy + 2];
      __global const float4* entry = table + 4 * (region >= 0 ? (uint)region : labels[yy * width + xx]);
      for (int k = 0; k < 4; ++k) p[k] += w * entry[k];
      total += w;
    }
  return total;
}

/* The two stroke layers, density d = 1 - LIC tone, with more pigment on the paper's peaks.
 * Coverage (default): d is the share of the pixel a layer's strokes cover, as in the search's model: the
 * Neugebauer mix of bare paper, each pencil over it and both (primaries[4 r ..], linear RGB, computed with
 * Kubelka-Munk at full stroke thickness). -D KM_THICKNESS: d is the thickness of each layer, composited
 * with Kubelka-Munk per pixel (pigments[4 r ..] = K and S of the bottom pencil, then of the top one).
 * A pixel's primaries (or pigments) are those of the regions in its 5x5 neighbourhood, weighted binomially:
 * one region's inside is unchanged, and where regions meet their pencils blend over a few pixels along a
 * smooth line instead of switching along the label map's pixel staircase (mixing K and S is how pigments mix). */
__kernel void km_composite(__global const float* lic_bottom, __global const float* lic_top, __global const float* paper,
                           __global const uint* labels, int width, int height, __global const float4* primaries,
                           __global const float4* pigments, float paper_texture, float grain, float thickness,
                           __global float4* out) {
  const int x0 = 8 * (int)get_global_id(0);
  const int y = get_global_id(1);
  if (x0 >= width || y >= height) return;
  const int last = min(x0 + 7, width - 1);
#ifdef KM_THICKNESS
  __global const float4* table = pigments;
#else
  __global const float4* table = primaries;
#endif
  /* A work-item takes 8 pixels of a row. Where their neighbourhoods lie in the image and in one region (most
   * of a picture), the strip mixes once: the same sums, in the same order, as each pixel's own mix. */
  const int region = (int)labels[y * width + x0];
  bool one_region = x0 >= 2 && last + 2 < width && y >= 2 && y + 2 < height;
  for (int yy = y - 2; yy <= y + 2 && one_region; ++yy)
    for (int xx = x0 - 2; xx <= last + 2 && one_region; ++xx) one_region = (int)labels[yy * width + xx] == region;
  float4 shared[4];
  const float shared_total = one_region ? mix_around(table, labels, width, height, x0, y, region, shared) : 0.0f;
  for (int x = x0; x <= last; ++x) {
    const int i = y * width + x;
    float4 p[4];
    float total = shared_total;
    if (one_region) {
      for (int k = 0; k < 4; ++k) p[k] = shared[k];
    } else {
      total = mix_around(table, labels, width, height, x, y, -1, p);
    }
    for (int k = 0; k < 4; ++k) p[k] /= total;
    const float h = paper[i];
    const float catch_ = 1.0f + grain * (2.0f * h - 1.0f);
    const float d_bottom = clamp((1.0f - lic_bottom[i]) * catch_, 0.0f, 1.0f);
    const float d_top = clamp((1.0f - lic_top[i]) * catch_, 0.0f, 1.0f);
    const float shade = 1.0f - paper_texture * (1.0f - h);
#ifdef KM_THICKNESS
    pastel_km_pigment bottom, top;
    bottom.k = rgb_of(p[0]);
    bottom.s = rgb_of(p[1]);
    top.k = rgb_of(p[2]);
    top.s = rgb_of(p[3]);
    const pastel_vec3 ground = pastel_scale(rgb_of(primaries[4 * labels[i]]), shade);
    const pastel_vec3 r = pastel_km_two_layers(top, thickness * d_top, bottom, thickness * d_bottom, ground);
#else
    const pastel_vec3 r = pastel_add(
        pastel_add(pastel_scale(rgb_of(p[0]), shade * (1.0f - d_bottom) * (1.0f - d_top)),
                   pastel_scale(rgb_of(p[1]), d_bottom * (1.0f - d_top))),
        pastel_add(pastel_scale(rgb_of(p[2]), (1.0f - d_bottom) * d_top),
                   pastel_scale(rgb_of(p[3]), d_bottom * d_top)));
#endif
    out[i] = (float4)(pastel_linear_to_srgb(r.x), pastel_linear_to_srgb(r.y), pastel_linear_to_srgb(r.z), 1.0f);
  }
}
