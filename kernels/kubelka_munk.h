/* Colour maths shared word for word by kernels and host (pipeline/kubelka_munk.hpp): sRGB to CIE XYZ,
 * Kubelka-Munk layers (a layer's reflectance and transmittance over a ground), and the duotone gamut of the
 * colored-pencil paper (Neugebauer primaries, mapping a colour to two densities), CIELAB and its differences.
 * Scalar code over a small struct, so it compiles as both OpenCL C and C++. The vector type, the gamut's
 * structs and the search's hot path come before it, from duotone_error.h. */

/* The transfer curve's power as exp2 of a scaled log2, as pastel_srgb_to_linear's. */
PASTEL_FN float pastel_linear_to_srgb(float c) {
  c = fmin(fmax(c, 0.0f), 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * native_exp2(native_log2(c) * (1.0f / 2.4f)) - 0.055f;
}

/* Reflectances are kept inside (0, 1): the KM inversion needs 0 < R_b < R_w < 1. */
#define PASTEL_KM_MIN_REFLECTANCE 0.005f
#define PASTEL_KM_MAX_REFLECTANCE 0.995f

/* K and S of one channel from its look over white (r_white) and over black (r_black), for unit thickness:
 * a = (r_w + (r_b - r_w + 1) / r_b) / 2, b = sqrt(a^2 - 1),
 * S = arccoth((b^2 - (a - r_w)(a - 1)) / (b (1 - r_w))) / b, K = S (a - 1). */
PASTEL_FN void pastel_km_coefficients(float r_white, float r_black, float* k, float* s) {
  const float rw = fmin(fmax(r_white, 2.0f * PASTEL_KM_MIN_REFLECTANCE), PASTEL_KM_MAX_REFLECTANCE);
  const float rb = fmin(fmax(r_black, PASTEL_KM_MIN_REFLECTANCE), rw - PASTEL_KM_MIN_REFLECTANCE);
  const float a = 0.5f * (rw + (rb - rw + 1.0f) / rb);
  const float b = sqrt(fmax(a * a - 1.0f, 1e-12f));
  const float arg = (b * b - (a - rw) * (a - 1.0f)) / (b * (1.0f - rw));
  const float scattering = 0.5f * log((arg + 1.0f) / (arg - 1.0f)) / b;
  *s = scattering;
  *k = scattering * (a - 1.0f);
}

/* Reflectance and transmittance of a layer of thickness d: R = sinh(bSd) / (a sinh(bSd) + b cosh(bSd)),
 * T = b / (a sinh(bSd) + b cosh(bSd)), written with e = exp(-2bSd) so thick layers do not overflow. */
PASTEL_FN void pastel_km_layer(float k, float s, float d, float* r, float* t) {
  const float a = (s + k) / s;
  const float b = sqrt(fmax(a * a - 1.0f, 1e-12f));
  const float x = b * s * d;
  const float e = exp(-2.0f * x);
  const float denominator = a * (1.0f - e) + b * (1.0f + e);
  *r = (1.0f - e) / denominator;
  *t = 2.0f * b * exp(-x) / denominator;
}

/* Layer 1 on top of layer 2. */
PASTEL_FN void pastel_km_composite(float r1, float t1, float r2, float t2, float* r, float* t) {
  const float inverse = 1.0f / (1.0f - r1 * r2);
  *r = r1 + t1 * t1 * r2 * inverse;
  *t = t1 * t2 * inverse;
}

/* A pencil colour as KM coefficients per channel, from its sRGB look over white and a transparency: over
 * black its linear reflectance drops by the factor (1 - transparency). */
typedef struct {
  pastel_vec3 k, s;
} pastel_km_pigment;

PASTEL_FN pastel_km_pigment pastel_km_pigment_from(pastel_vec3 srgb, float transparency) {
  pastel_km_pigment p;
  const float rw[3] = {pastel_srgb_to_linear(srgb.x), pastel_srgb_to_linear(srgb.y), pastel_srgb_to_linear(srgb.z)};
  float k[3], s[3];
  for (int c = 0; c < 3; ++c) pastel_km_coefficients(rw[c], rw[c] * (1.0f - transparency), &k[c], &s[c]);
  p.k = pastel_vec3_make(k[0], k[1], k[2]);
  p.s = pastel_vec3_make(s[0], s[1], s[2]);
  return p;
}

/* Linear reflectance of `top` (thickness d_top) over `bottom` (d_bottom) over paper of reflectance `paper`. */
PASTEL_FN pastel_vec3 pastel_km_two_layers(pastel_km_pigment top, float d_top, pastel_km_pigment bottom,
                                           float d_bottom, pastel_vec3 paper) {
  const float kt[3] = {top.k.x, top.k.y, top.k.z}, st[3] = {top.s.x, top.s.y, top.s.z};
  const float kb[3] = {bottom.k.x, bottom.k.y, bottom.k.z}, sb[3] = {bottom.s.x, bottom.s.y, bottom.s.z};
  const float rp[3] = {paper.x, paper.y, paper.z};
  float out[3];
  for (int c = 0; c < 3; ++c) {
    float r1, t1, r2, t2, r12, t12, r, t;
    pastel_km_layer(kt[c], st[c], d_top, &r1, &t1);
    pastel_km_layer(kb[c], sb[c], d_bottom, &r2, &t2);
    pastel_km_composite(r1, t1, r2, t2, &r12, &t12);
    /* The paper is an opaque layer: R = rp, T = 0. */
    pastel_km_composite(r12, t12, rp[c], 0.0f, &r, &t);
    out[c] = r;
  }
  return pastel_vec3_make(out[0], out[1], out[2]);
}

/* A gamut from its four primaries, the separation axis following from the two pencils. */
PASTEL_FN pastel_duotone pastel_duotone_make(pastel_vec3 g0, pastel_vec3 g1, pastel_vec3 g2, pastel_vec3 g12) {
  pastel_duotone g;
  g.g0 = g0;
  g.g1 = g1;
  g.g2 = g2;
  g.g12 = g12;
  pastel_vec3 d = pastel_sub(g2, g1);
  d.y = 0.0f;
  const float len = sqrt(pastel_dot(d, d));
  g.separation = len > 1e-8f ? pastel_scale(d, 1.0f / len) : pastel_vec3_make(1.0f, 0.0f, 0.0f);
  return g;
}

/* The gamut of a pair of pencils (sRGB) at one transparency: white paper, each pencil over it (itself, as
 * the paper assumes), and the second laid over the first, unit thickness each, by Kubelka-Munk. */
PASTEL_FN pastel_duotone pastel_pair_gamut(pastel_vec3 first, pastel_vec3 second, float transparency) {
  const pastel_km_pigment p1 = pastel_km_pigment_from(first, transparency);
  const pastel_km_pigment p2 = pastel_km_pigment_from(second, transparency);
  const pastel_vec3 white = pastel_vec3_make(1.0f, 1.0f, 1.0f);
  return pastel_duotone_make(pastel_linear_to_xyz(white), pastel_srgb_to_xyz(first), pastel_srgb_to_xyz(second),
                             pastel_linear_to_xyz(pastel_km_two_layers(p2, 1.0f, p1, 1.0f, white)));
}

PASTEL_FN pastel_ranges pastel_empty_ranges(void) {
  pastel_ranges r;
  r.y_lo = 1e30f;
  r.y_hi = -1e30f;
  r.s_lo = 1e30f;
  r.s_hi = -1e30f;
  return r;
}

PASTEL_FN pastel_ranges pastel_extend_ranges(pastel_ranges r, pastel_duotone g, pastel_vec3 c) {
  const float s = pastel_dot(c, g.separation);
  r.y_lo = fmin(r.y_lo, c.y);
  r.y_hi = fmax(r.y_hi, c.y);
  r.s_lo = fmin(r.s_lo, s);
  r.s_hi = fmax(r.s_hi, s);
  return r;
}

PASTEL_FN pastel_ranges pastel_gamut_ranges(pastel_duotone g) {
  pastel_ranges r = pastel_empty_ranges();
  r = pastel_extend_ranges(r, g, g.g0);
  r = pastel_extend_ranges(r, g, g.g1);
  r = pastel_extend_ranges(r, g, g.g2);
  return pastel_extend_ranges(r, g, g.g12);
}

/* The ranges of the whole sRGB cube on this gamut's axes: the source ranges when a picture is fitted into
 * the gamut, as printing does with a full image. */
PASTEL_FN pastel_ranges pastel_display_ranges(pastel_duotone g) {
  pastel_ranges r = pastel_empty_ranges();
  for (int corner = 0; corner < 8; ++corner) {
    const pastel_vec3 rgb = pastel_vec3_make((float)(corner & 1), (float)((corner >> 1) & 1), (float)((corner >> 2) & 1));
    r = pastel_extend_ranges(r, g, pastel_linear_to_xyz(rgb));
  }
  return r;
}

/* How far a pencil's hue strays from a region's (both CIELAB), in units of chroma: for a region of clear hue
 * (chroma 8 and more) half the part of the pencil's chroma that does not point the region's way,
 * C_p (1 - cos dh) / 2: 0 for the same hue or a neutral pencil, C_p for the opposite hue; for a grey region
 * the pencil's whole chroma, since every hue is foreign to it; in between, a blend by the region's chroma. */
PASTEL_FN float pastel_hue_mismatch(pastel_vec3 region, pastel_vec3 pencil) {
  const float c_region = sqrt(region.y * region.y + region.z * region.z);
  const float c_pencil = sqrt(pencil.y * pencil.y + pencil.z * pencil.z);
  const float along = c_region > 1e-3f ? (region.y * pencil.y + region.z * pencil.z) / c_region : 0.0f;
  const float hue_weight = fmin(c_region / 8.0f, 1.0f);
  return c_pencil - hue_weight * 0.5f * (c_pencil + along);
}

PASTEL_FN pastel_duotone_lab pastel_gamut_lab(pastel_duotone g) {
  pastel_duotone_lab l;
  l.l0 = pastel_xyz_to_lab(g.g0);
  l.l1 = pastel_xyz_to_lab(g.g1);
  l.l2 = pastel_xyz_to_lab(g.g2);
  l.l12 = pastel_xyz_to_lab(g.g12);
  return l;
}
