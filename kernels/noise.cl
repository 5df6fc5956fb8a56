/* Bold noise (pastel paper §4.1-4.2): each kept dart becomes an oriented rectangle with a coordinated colour
 * on one of LAYERS layers, deposited by a gather so the result never depends on scheduling.
 * Darts are binned in cells of `cell` pixels, at least the largest reach (darts.cl). */

/* Stochastic colour coordination (eqs. 2-3): with probability `strength`, one γ per dart turns every channel
 * c_k with γ <= c_k into 1 (lighter; E = 2c - c²), or with -D DARKER every channel with γ >= c_k into 0
 * (E = c²). The dart then goes to a layer by the saturation of its final colour: LAYERS equal bands of
 * saturation, the most saturated band on top unless -D SATURATED_BELOW. colour[k] = (r, g, b, layer).
 * -D MONOCHROME samples the luminance instead of the colour (charcoal). */
__kernel void coordinate_colors(__global const uint* dart_ids, __global const float4* shape, uint count,
                                __global const float4* rgb, int width, uint seed, float strength,
                                __global float4* color) {
  const uint k = get_global_id(0);
  if (k >= count) return;
  const uint id = dart_ids[k];
  const float2 p = shape[k].xy;
  float3 c = rgb[(int)p.y * width + (int)p.x].xyz;
#ifdef MONOCHROME
  c = (float3)(0.299f * c.x + 0.587f * c.y + 0.114f * c.z);
#endif
  if (pastel_uniform(seed, PASTEL_STREAM_DART_COORDINATE, id) < strength) {
    const float gamma = pastel_uniform(seed, PASTEL_STREAM_DART_GAMMA, id);
#ifdef DARKER
    c = select(c, (float3)(0.0f), (int3)(gamma >= c.x, gamma >= c.y, gamma >= c.z) * -1);
#else
    c = select(c, (float3)(1.0f), (int3)(gamma <= c.x, gamma <= c.y, gamma <= c.z) * -1);
#endif
  }
  const float hi = fmax(c.x, fmax(c.y, c.z));
  const float lo = fmin(c.x, fmin(c.y, c.z));
  const float saturation = hi > 0.0f ? (hi - lo) / hi : 0.0f;
  int layer = min((int)(saturation * (float)LAYERS), LAYERS - 1);
#ifdef SATURATED_BELOW
  layer = LAYERS - 1 - layer;
#endif
  color[k] = (float4)(c, (float)layer);
}

/* Area of the unit pixel square with corner (px, py) inside the rectangle |u| <= hl, |v| <= hw of a dart
 * centred at c with axis (cs, sn): the square, in the dart's frame, clipped against the four half-planes. */
inline int clip_half_plane(float2* poly, int n, float2 normal, float limit, float2* out) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const float2 a = poly[i];
    const float2 b = poly[(i + 1) % n];
    const float da = dot(a, normal) - limit;
    const float db = dot(b, normal) - limit;
    if (da <= 0.0f) out[m++] = a;
    if ((da < 0.0f) != (db < 0.0f) && da != db) out[m++] = a + (b - a) * (da / (da - db));
  }
  return m;
}

float square_rectangle_overlap(float2 corner, float2 c, float cs, float sn, float hl, float hw) {
  float2 a[8], b[8];
  const float2 offsets[4] = {(float2)(0.0f, 0.0f), (float2)(1.0f, 0.0f), (float2)(1.0f, 1.0f), (float2)(0.0f, 1.0f)};
  for (int i = 0; i < 4; ++i) {
    const float2 q = corner + offsets[i] - c;
    a[i] = (float2)(q.x * cs + q.y * sn, -q.x * sn + q.y * cs);
  }
  int n = 4;
  n = clip_half_plane(a, n, (float2)(1.0f, 0.0f), hl, b);
  n = clip_half_plane(b, n, (float2)(-1.0f, 0.0f), hl, a);
  n = clip_half_plane(a, n, (float2)(0.0f, 1.0f), hw, b);
  n = clip_half_plane(b, n, (float2)(0.0f, -1.0f), hw, a);
  float twice_area = 0.0f;
  for (int i = 0; i < n; ++i) {
    const float2 p = a[i];
    const float2 q = a[(i + 1) % n];
    twice_area += p.x * q.y - q.x * p.y;
  }
  return 0.5f * fabs(twice_area);
}

/* noise[layer * pixels + i] = (d c, d): d = min(1, Σδ), c = Σδc / Σδ, premultiplied for the thick filter. */
__kernel void deposit_bold_noise(__global const float4* shape, __global const float4* size,
                                 __global const float4* color, __global const uint2* cell_ranges, int cell,
                                 int neighbours, float max_reach, int cells_x, int cells_y, int width, int height,
                                 __global float4* noise) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  float density[LAYERS];
  float3 pigment[LAYERS];
  for (int l = 0; l < LAYERS; ++l) {
    density[l] = 0.0f;
    pigment[l] = (float3)(0.0f);
  }
  const float2 corner = (float2)((float)x, (float)y);
  const float2 centre = corner + 0.5f;
  const int cx = x / cell;
  const int cy = y / cell;
  /* Only the cells within `neighbours` of this one can hold a dart that reaches it. Most darts there are
   * still out of reach: the largest reach rejects them on the centre alone, before their size is read. */
  const float max_reach_squared = max_reach * max_reach;
  for (int ny = max(cy - neighbours, 0); ny <= min(cy + neighbours, cells_y - 1); ++ny) {
    for (int nx = max(cx - neighbours, 0); nx <= min(cx + neighbours, cells_x - 1); ++nx) {
      const uint2 range = cell_ranges[ny * cells_x + nx];
      for (uint k = range.x; k < range.y; ++k) {
        const float4 s = shape[k];
        const float2 q = centre - s.xy;
        const float distance_squared = dot(q, q);
        if (distance_squared > max_reach_squared) continue;
        const float4 z = size[k];
        if (distance_squared > z.z * z.z) continue;
        const float cs = s.z;
        const float sn = s.w;
        const float u = fabs(q.x * cs + q.y * sn);
        const float v = fabs(-q.x * sn + q.y * cs);
        /* Half the pixel diagonal decides between "all in", "all out" and an exact clip. */
        const float margin = 0.70710678f;
        float delta;
        if (u >= z.x + margin || v >= z.y + margin) continue;
        if (u <= z.x - margin && v <= z.y - margin) {
          delta = 1.0f;
        } else {
          delta = square_rectangle_overlap(corner, s.xy, cs, sn, z.x, z.y);
        }
        const float4 c = color[k];
        const int layer = (int)c.w;
        density[layer] += delta;
        pigment[layer] += delta * c.xyz;
      }
    }
  }
  const int pixels = width * height;
  for (int l = 0; l < LAYERS; ++l) {
    const float d = fmin(1.0f, density[l]);
    const float3 c = density[l] > 0.0f ? pigment[l] / density[l] : (float3)(0.0f);
    noise[l * pixels + y * width + x] = (float4)(d * c, d);
  }
}
