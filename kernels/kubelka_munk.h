/* Colour maths shared word for word by kernels and host (pipeline/kubelka_munk.hpp): sRGB to CIE XYZ,
 * Kubelka-Munk layers (a layer's reflectance and transmittance over a ground), and the duotone gamut of the
 * colored-pencil paper (Neugebauer primaries, mapping a colour to two densities), CIELAB and its differences.
 * Scalar code over a small struct, so it compiles as both OpenCL C and C++. */

/* For the functions a kernel calls once per sample of a loop: PoCL kept these calls (they take the gamut by
 * value), and inlining them made the colored-pencil search 1.5x faster. */
#define PASTEL_HOT_FN PASTEL_FN __attribute__((always_inline))

typedef struct {
  float x, y, z;
} pastel_vec3;

PASTEL_FN pastel_vec3 pastel_vec3_make(float x, float y, float z) {
  pastel_vec3 v;
  v.x = x;
  v.y = y;
  v.z = z;
  return v;
}
PASTEL_FN pastel_vec3 pastel_add(pastel_vec3 a, pastel_vec3 b) { return pastel_vec3_make(a.x + b.x, a.y + b.y, a.z + b.z); }
PASTEL_FN pastel_vec3 pastel_sub(pastel_vec3 a, pastel_vec3 b) { return pastel_vec3_make(a.x - b.x, a.y - b.y, a.z - b.z); }
PASTEL_FN pastel_vec3 pastel_scale(pastel_vec3 a, float s) { return pastel_vec3_make(a.x * s, a.y * s, a.z * s); }
PASTEL_FN float pastel_dot(pastel_vec3 a, pastel_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

/* The transfer curves' powers as exp2 of a scaled log2: PoCL's pow took most of the per-pixel colored-pencil
 * kernels' time (three per pixel each way), and the two differ by a few ulps, far under a step of 8 bits. */
PASTEL_FN float pastel_srgb_to_linear(float c) {
  return c <= 0.04045f ? c / 12.92f : native_exp2(2.4f * native_log2((c + 0.055f) / 1.055f));
}
PASTEL_FN float pastel_linear_to_srgb(float c) {
  c = fmin(fmax(c, 0.0f), 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * native_exp2(native_log2(c) * (1.0f / 2.4f)) - 0.055f;
}

/* Linear RGB (D65) to XYZ. */
PASTEL_FN pastel_vec3 pastel_linear_to_xyz(pastel_vec3 c) {
  return pastel_vec3_make(0.4124f * c.x + 0.3576f * c.y + 0.1805f * c.z, 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z,
                          0.0193f * c.x + 0.1192f * c.y + 0.9505f * c.z);
}

PASTEL_FN pastel_vec3 pastel_srgb_to_xyz(pastel_vec3 c) {
  return pastel_linear_to_xyz(
      pastel_vec3_make(pastel_srgb_to_linear(c.x), pastel_srgb_to_linear(c.y), pastel_srgb_to_linear(c.z)));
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

/* The duotone gamut: Neugebauer primaries in XYZ (paper, colour 1, colour 2, both), the luminance axis
 * (XYZ's Y) and the separation axis (g2 - g1 with its Y part removed, normalized). */
typedef struct {
  pastel_vec3 g0, g1, g2, g12;
  pastel_vec3 separation;
} pastel_duotone;

PASTEL_FN pastel_vec3 pastel_neugebauer(pastel_duotone g, float a1, float a2) {
  return pastel_add(pastel_add(pastel_scale(g.g0, (1.0f - a1) * (1.0f - a2)), pastel_scale(g.g1, a1 * (1.0f - a2))),
                    pastel_add(pastel_scale(g.g2, (1.0f - a1) * a2), pastel_scale(g.g12, a1 * a2)));
}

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

/* Densities (a1, a2) of the gamut point whose luminance is `y` and separation `s`: the projection along
 * the third axis Y x S onto the bilinear surface. Both coordinates of P(a1, a2) are bilinear in a1, a2;
 * eliminating a1 leaves a quadratic in a2, whose root in [0, 1] (or nearest to it) is taken. */
PASTEL_HOT_FN void pastel_duotone_densities(pastel_duotone g, float y, float s, float* a1, float* a2) {
  /* y(a1, a2) = y0 + ya a1 + yb a2 + yc a1 a2, the same for s. */
  const float y0 = g.g0.y, ya = g.g1.y - g.g0.y, yb = g.g2.y - g.g0.y, yc = g.g12.y - g.g1.y - g.g2.y + g.g0.y;
  const float s00 = pastel_dot(g.g0, g.separation), s10 = pastel_dot(g.g1, g.separation);
  const float s01 = pastel_dot(g.g2, g.separation), s11 = pastel_dot(g.g12, g.separation);
  const float sa = s10 - s00, sb = s01 - s00, sc = s11 - s10 - s01 + s00;
  /* a1 = (y - y0 - yb a2) / (ya + yc a2); substituting into the s equation gives q2 a2^2 + q1 a2 + q0 = 0. */
  const float dy = y - y0, ds = s - s00;
  const float q2 = sb * yc - sc * yb;
  const float q1 = sb * ya + sa * (-yb) + sc * dy - ds * yc;
  const float q0 = sa * dy - ds * ya;
  float roots[2];
  int count = 1;
  if (fabs(q2) < 1e-9f) {
    roots[0] = fabs(q1) > 1e-12f ? -q0 / q1 : 0.0f;
  } else {
    /* The form that never subtracts nearly equal numbers: the textbook one loses the small root. */
    const float root = sqrt(fmax(q1 * q1 - 4.0f * q2 * q0, 0.0f));
    const float q = -0.5f * (q1 + (q1 < 0.0f ? -root : root));
    roots[0] = q / q2;
    roots[1] = fabs(q) > 1e-30f ? q0 / q : roots[0];
    count = 2;
  }
  /* Of the candidate solutions, the one whose (a1, a2) lies nearest the unit square. */
  float best_violation = 1e30f;
  *a1 = 0.0f;
  *a2 = 0.0f;
  for (int i = 0; i < count; ++i) {
    const float c2 = roots[i];
    const float denominator = ya + yc * c2;
    const float c1 = fabs(denominator) > 1e-9f ? (dy - yb * c2) / denominator : 0.0f;
    const float violation = fmax(0.0f, fmax(-c1, c1 - 1.0f)) + fmax(0.0f, fmax(-c2, c2 - 1.0f));
    if (violation < best_violation) {
      best_violation = violation;
      *a1 = fmin(fmax(c1, 0.0f), 1.0f);
      *a2 = fmin(fmax(c2, 0.0f), 1.0f);
    }
  }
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

/* Luminance and separation ranges, of a gamut's primaries or of a region's colours. */
typedef struct {
  float y_lo, y_hi, s_lo, s_hi;
} pastel_ranges;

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

/* Linear map of v from [lo, hi] into [to_lo, to_hi]; a degenerate source maps to the target's middle. */
PASTEL_FN float pastel_remap(float v, float lo, float hi, float to_lo, float to_hi) {
  return hi - lo > 1e-6f ? to_lo + (v - lo) / (hi - lo) * (to_hi - to_lo) : 0.5f * (to_lo + to_hi);
}

/* The colored-pencil paper's three steps: the colour's luminance and separation moved linearly from the
 * region's ranges into the gamut's, then projected onto the gamut along Y x S. */
PASTEL_HOT_FN void pastel_map_to_gamut(pastel_duotone g, pastel_ranges source, pastel_ranges target, pastel_vec3 c,
                                       float* a1, float* a2) {
  const float y = pastel_remap(c.y, source.y_lo, source.y_hi, target.y_lo, target.y_hi);
  const float s = pastel_remap(pastel_dot(c, g.separation), source.s_lo, source.s_hi, target.s_lo, target.s_hi);
  pastel_duotone_densities(g, y, s, a1, a2);
}

/* The cube root of t > 0: a third of its bits as the first guess (within 3.5%), then three Newton steps
 * (each squares the relative error: float precision). Arithmetic only: the colour search takes three for
 * every colour it scores, and with exp2(log2(t) / 3) its kernel took 1.47 times as long. */
PASTEL_HOT_FN float pastel_cube_root(float t) {
  float y = as_float(as_int(t) / 3 + 709921077);
  y = y - (y * y * y - t) / (3.0f * y * y);
  y = y - (y * y * y - t) / (3.0f * y * y);
  return y - (y * y * y - t) / (3.0f * y * y);
}

/* CIELAB of an XYZ colour, against the white of pastel_linear_to_xyz (D65: 0.9505, 1, 1.089). */
PASTEL_FN float pastel_lab_f(float t) {
  return t > 0.008856452f ? pastel_cube_root(t) : 7.787037f * t + 16.0f / 116.0f;
}
PASTEL_FN pastel_vec3 pastel_xyz_to_lab(pastel_vec3 c) {
  const float fx = pastel_lab_f(c.x / 0.9505f), fy = pastel_lab_f(c.y), fz = pastel_lab_f(c.z / 1.089f);
  return pastel_vec3_make(116.0f * fy - 16.0f, 500.0f * (fx - fy), 200.0f * (fy - fz));
}

/* The squared CIE94 difference (graphic-arts weights) of `lab` from the reference colour `reference`: lightness,
 * chroma and hue differences, the last two divided by 1 + 0.045 C and 1 + 0.015 C of the reference, so a
 * given shift counts less in a saturated colour, as the eye weighs it (CIEDE2000's main terms, without trig). */
PASTEL_FN float pastel_delta_e94_squared(pastel_vec3 reference, pastel_vec3 lab) {
  const float c_ref = sqrt(reference.y * reference.y + reference.z * reference.z);
  const float c = sqrt(lab.y * lab.y + lab.z * lab.z);
  const float dl = reference.x - lab.x, dc = c_ref - c, da = reference.y - lab.y, db = reference.z - lab.z;
  const float dh_squared = fmax(da * da + db * db - dc * dc, 0.0f);
  const float sc = 1.0f + 0.045f * c_ref, sh = 1.0f + 0.015f * c_ref;
  return dl * dl + dc * dc / (sc * sc) + dh_squared / (sh * sh);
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

/* A gamut's primaries in CIELAB, for the error below. */
typedef struct {
  pastel_vec3 l0, l1, l2, l12;
} pastel_duotone_lab;

PASTEL_FN pastel_duotone_lab pastel_gamut_lab(pastel_duotone g) {
  pastel_duotone_lab l;
  l.l0 = pastel_xyz_to_lab(g.g0);
  l.l1 = pastel_xyz_to_lab(g.g1);
  l.l2 = pastel_xyz_to_lab(g.g2);
  l.l12 = pastel_xyz_to_lab(g.g12);
  return l;
}

/* How far, against a colour `reference` (CIELAB), a drawing of the gamut's primaries at densities (a1, a2)
 * looks when seen low-passed over 1 / variance_weight pixels: the root of the squared CIE94 difference of its
 * Neugebauer colour plus the weight times the CIELAB variance of strokes that cover a pixel or not. Weight 0
 * judges the low-passed drawing only; a positive one penalizes pairs that match a colour only on average. */
PASTEL_HOT_FN float pastel_lowpass_error(pastel_duotone g, pastel_duotone_lab lab, float a1, float a2, pastel_vec3 reference,
                                         float variance_weight) {
  const pastel_vec3 p = pastel_xyz_to_lab(pastel_neugebauer(g, a1, a2));
  float squared = pastel_delta_e94_squared(reference, p);
  if (variance_weight > 0.0f) {
    const pastel_vec3 d0 = pastel_sub(lab.l0, p), d1 = pastel_sub(lab.l1, p), d2 = pastel_sub(lab.l2, p),
                      d12 = pastel_sub(lab.l12, p);
    const float variance = (1.0f - a1) * (1.0f - a2) * pastel_dot(d0, d0) + a1 * (1.0f - a2) * pastel_dot(d1, d1) +
                           (1.0f - a1) * a2 * pastel_dot(d2, d2) + a1 * a2 * pastel_dot(d12, d12);
    squared += variance_weight * variance;
  }
  return sqrt(squared);
}
