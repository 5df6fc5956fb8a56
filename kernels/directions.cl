/* The stroke direction per pixel, after Sun & Huang's region rule.
 * region_flow[r] = (dx, dy, spread, flags): the region's dominant stroke direction (unit), the spread
 * D_i/m_i of its Sobel directions, and bit 0 set when the region is coherent (spread under the threshold)
 * or has no texture at all (then the direction is the default angle).
 *
 * rule, as the host's DirectionRule counts them:
 * 0, pastel: the ETF where it is defined and the pixel is not flat, the region's direction elsewhere.
 * 1, pencil: the region's direction in coherent regions and where the pixel is flat (its gradient under
 * flat_threshold: there its own direction is noise, and LIC along noise draws fingerprint swirls), the
 * pixel's own elsewhere (§4.3, generalised to flat parts of textured regions).
 * 2, classic (Mao et al.'s LIC filter): one direction per region, its dominant one where it is
 * coherent, a seeded random one where it is not (region_angle, from the host: per pixel, PoCL's cos and sin
 * took 90% of the kernel's time).
 * The result is then turned by the rotation (cos, sin). A render runs one rule over every pixel, so the
 * branch costs nothing, and the rules share one program. */

__kernel void stroke_directions(__global const float2* own_field, __global const float* magnitude,
                                __global const uint* labels, __global const float4* region_flow,
                                __global const float2* region_angle, int count, int rule, float flat_threshold,
                                float rotate_cos, float rotate_sin, __global float2* direction) {
  const int i = get_global_id(0);
  if (i >= count) return;
  const float4 region = region_flow[labels[i]];
  const float2 own = own_field[i];
  const bool defined = dot(own, own) > 0.25f;
  const bool coherent = (((int)region.w) & 1) != 0;
  float2 d;
  if (rule == 2) {
    d = coherent ? region.xy : region_angle[labels[i]];
  } else {
    const bool flat = magnitude[i] < flat_threshold;
    const bool use_region = !defined || (rule == 0 ? flat && coherent : coherent || flat);
    d = use_region ? region.xy : own;
  }
  /* An exact identity when the rotation is zero, so the rules above are reproduced bit for bit. */
  direction[i] = rotate_sin == 0.0f ? d : (float2)(rotate_cos * d.x - rotate_sin * d.y, rotate_sin * d.x + rotate_cos * d.y);
}
