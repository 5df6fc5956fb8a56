/* The colour search's and the densities' hot path, shared word for word by kernels and host: sRGB to XYZ, a
 * colour mapped onto a duotone gamut (two densities) and the error of the low-passed drawing, with the small
 * structs and CIELAB maths they use. Written once over PASTEL_LANES lanes: 1 (scalar float; for the host,
 * pipeline/kubelka_munk.hpp, and every kernel) or 8 (float8, names ending in _x8, for colored_pencil.cl: the
 * search scores 8 candidates a work-item, since PoCL left its scalar code unvectorized). Every choice is a ?: on
 * values, which OpenCL C takes lane by lane for vectors, so both forms do the same operations in the same order;
 * only native_exp2 and native_log2 (the sRGB curve) may round a vector's lanes otherwise than a scalar's, in the
 * last bits. */

#ifndef PASTEL_HOT_FN
/* For the functions a kernel calls once per sample of a loop: PoCL kept these calls (they take the gamut by
 * value), and inlining them made the colored-pencil search 1.5x faster. */
#define PASTEL_HOT_FN PASTEL_FN __attribute__((always_inline))
#endif

#if defined(PASTEL_LANES) && PASTEL_LANES == 8
#define PASTEL_REAL float8
#define PASTEL_INT int8
#define PASTEL_NAMED(name) name##_x8
#define PASTEL_AS_INT as_int8
#define PASTEL_AS_REAL as_float8
#else
#define PASTEL_REAL float
#define PASTEL_INT int
#define PASTEL_NAMED(name) name
#define PASTEL_AS_INT as_int
#define PASTEL_AS_REAL as_float
#endif
#define pastel_vec3_T PASTEL_NAMED(pastel_vec3)
#define pastel_duotone_T PASTEL_NAMED(pastel_duotone)
#define pastel_ranges_T PASTEL_NAMED(pastel_ranges)
#define pastel_duotone_lab_T PASTEL_NAMED(pastel_duotone_lab)

typedef struct {
  PASTEL_REAL x, y, z;
} pastel_vec3_T;

PASTEL_FN pastel_vec3_T PASTEL_NAMED(pastel_vec3_make)(PASTEL_REAL x, PASTEL_REAL y, PASTEL_REAL z) {
  pastel_vec3_T v;
  v.x = x;
  v.y = y;
  v.z = z;
  return v;
}
PASTEL_FN pastel_vec3_T PASTEL_NAMED(pastel_add)(pastel_vec3_T a, pastel_vec3_T b) {
  return PASTEL_NAMED(pastel_vec3_make)(a.x + b.x, a.y + b.y, a.z + b.z);
}
PASTEL_FN pastel_vec3_T PASTEL_NAMED(pastel_sub)(pastel_vec3_T a, pastel_vec3_T b) {
  return PASTEL_NAMED(pastel_vec3_make)(a.x - b.x, a.y - b.y, a.z - b.z);
}
PASTEL_FN pastel_vec3_T PASTEL_NAMED(pastel_scale)(pastel_vec3_T a, PASTEL_REAL s) {
  return PASTEL_NAMED(pastel_vec3_make)(a.x * s, a.y * s, a.z * s);
}
PASTEL_FN PASTEL_REAL PASTEL_NAMED(pastel_dot)(pastel_vec3_T a, pastel_vec3_T b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

/* The transfer curves' powers as exp2 of a scaled log2: PoCL's pow took most of the per-pixel colored-pencil
 * kernels' time (three per pixel each way), and the two differ by a few ulps, far under a step of 8 bits. */
PASTEL_FN PASTEL_REAL PASTEL_NAMED(pastel_srgb_to_linear)(PASTEL_REAL c) {
  return c <= 0.04045f ? c / 12.92f : native_exp2(2.4f * native_log2((c + 0.055f) / 1.055f));
}

/* Linear RGB (D65) to XYZ. */
PASTEL_FN pastel_vec3_T PASTEL_NAMED(pastel_linear_to_xyz)(pastel_vec3_T c) {
  return PASTEL_NAMED(pastel_vec3_make)(0.4124f * c.x + 0.3576f * c.y + 0.1805f * c.z,
                                        0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z,
                                        0.0193f * c.x + 0.1192f * c.y + 0.9505f * c.z);
}

PASTEL_FN pastel_vec3_T PASTEL_NAMED(pastel_srgb_to_xyz)(pastel_vec3_T c) {
  return PASTEL_NAMED(pastel_linear_to_xyz)(PASTEL_NAMED(pastel_vec3_make)(PASTEL_NAMED(pastel_srgb_to_linear)(c.x),
                                                                           PASTEL_NAMED(pastel_srgb_to_linear)(c.y),
                                                                           PASTEL_NAMED(pastel_srgb_to_linear)(c.z)));
}

/* The duotone gamut: Neugebauer primaries in XYZ (paper, colour 1, colour 2, both), the luminance axis
 * (XYZ's Y) and the separation axis (g2 - g1 with its Y part removed, normalized). */
typedef struct {
  pastel_vec3_T g0, g1, g2, g12;
  pastel_vec3_T separation;
} pastel_duotone_T;

PASTEL_FN pastel_vec3_T PASTEL_NAMED(pastel_neugebauer)(pastel_duotone_T g, PASTEL_REAL a1, PASTEL_REAL a2) {
  return PASTEL_NAMED(pastel_add)(PASTEL_NAMED(pastel_add)(PASTEL_NAMED(pastel_scale)(g.g0, (1.0f - a1) * (1.0f - a2)),
                                                           PASTEL_NAMED(pastel_scale)(g.g1, a1 * (1.0f - a2))),
                                  PASTEL_NAMED(pastel_add)(PASTEL_NAMED(pastel_scale)(g.g2, (1.0f - a1) * a2),
                                                           PASTEL_NAMED(pastel_scale)(g.g12, a1 * a2)));
}

/* Luminance and separation ranges, of a gamut's primaries or of a region's colours. */
typedef struct {
  PASTEL_REAL y_lo, y_hi, s_lo, s_hi;
} pastel_ranges_T;

/* Linear map of v from [lo, hi] into [to_lo, to_hi]; a degenerate source maps to the target's middle. */
PASTEL_FN PASTEL_REAL PASTEL_NAMED(pastel_remap)(PASTEL_REAL v, PASTEL_REAL lo, PASTEL_REAL hi, PASTEL_REAL to_lo,
                                                 PASTEL_REAL to_hi) {
  return hi - lo > 1e-6f ? to_lo + (v - lo) / (hi - lo) * (to_hi - to_lo) : 0.5f * (to_lo + to_hi);
}

/* Densities (a1, a2) of the gamut point whose luminance is `y` and separation `s`: the projection along
 * the third axis Y x S onto the bilinear surface. Both coordinates of P(a1, a2) are bilinear in a1, a2;
 * eliminating a1 leaves a quadratic in a2, whose root in [0, 1] (or nearest to it) is taken. */
PASTEL_HOT_FN void PASTEL_NAMED(pastel_duotone_densities)(pastel_duotone_T g, PASTEL_REAL y, PASTEL_REAL s,
                                                          PASTEL_REAL* a1, PASTEL_REAL* a2) {
  /* y(a1, a2) = y0 + ya a1 + yb a2 + yc a1 a2, the same for s. */
  const PASTEL_REAL y0 = g.g0.y, ya = g.g1.y - g.g0.y, yb = g.g2.y - g.g0.y, yc = g.g12.y - g.g1.y - g.g2.y + g.g0.y;
  const PASTEL_REAL s00 = PASTEL_NAMED(pastel_dot)(g.g0, g.separation),
                    s10 = PASTEL_NAMED(pastel_dot)(g.g1, g.separation);
  const PASTEL_REAL s01 = PASTEL_NAMED(pastel_dot)(g.g2, g.separation),
                    s11 = PASTEL_NAMED(pastel_dot)(g.g12, g.separation);
  const PASTEL_REAL sa = s10 - s00, sb = s01 - s00, sc = s11 - s10 - s01 + s00;
  /* a1 = (y - y0 - yb a2) / (ya + yc a2); substituting into the s equation gives q2 a2^2 + q1 a2 + q0 = 0. */
  const PASTEL_REAL dy = y - y0, ds = s - s00;
  const PASTEL_REAL q2 = sb * yc - sc * yb;
  const PASTEL_REAL q1 = sb * ya + sa * (-yb) + sc * dy - ds * yc;
  const PASTEL_REAL q0 = sa * dy - ds * ya;
  /* A linear equation where q2 vanishes (one root), else the quadratic's two roots in the form that never
   * subtracts nearly equal numbers: the textbook one loses the small root. */
  const PASTEL_INT linear = fabs(q2) < 1e-9f;
  const PASTEL_REAL root = sqrt(fmax(q1 * q1 - 4.0f * q2 * q0, 0.0f));
  const PASTEL_REAL q = -0.5f * (q1 + (q1 < 0.0f ? -root : root));
  const PASTEL_REAL c2_first = linear ? (fabs(q1) > 1e-12f ? -q0 / q1 : 0.0f) : q / q2;
  const PASTEL_REAL c2_second = fabs(q) > 1e-30f ? q0 / q : c2_first;
  /* Of the candidate solutions, the one whose (a1, a2) lies nearest the unit square; (0, 0) where none is
   * nearer than 1e30. */
  const PASTEL_REAL denominator_first = ya + yc * c2_first, denominator_second = ya + yc * c2_second;
  const PASTEL_REAL c1_first = fabs(denominator_first) > 1e-9f ? (dy - yb * c2_first) / denominator_first : 0.0f;
  const PASTEL_REAL c1_second = fabs(denominator_second) > 1e-9f ? (dy - yb * c2_second) / denominator_second : 0.0f;
  const PASTEL_REAL violation_first =
      fmax(fmax(-c1_first, c1_first - 1.0f), 0.0f) + fmax(fmax(-c2_first, c2_first - 1.0f), 0.0f);
  const PASTEL_REAL violation_second =
      fmax(fmax(-c1_second, c1_second - 1.0f), 0.0f) + fmax(fmax(-c2_second, c2_second - 1.0f), 0.0f);
  const PASTEL_INT takes_first = violation_first < 1e30f;
  const PASTEL_REAL best_violation = takes_first ? violation_first : 1e30f;
  const PASTEL_INT takes_second = !linear && violation_second < best_violation;
  const PASTEL_REAL c1 = takes_second ? c1_second : (takes_first ? c1_first : 0.0f);
  const PASTEL_REAL c2 = takes_second ? c2_second : (takes_first ? c2_first : 0.0f);
  *a1 = fmin(fmax(c1, 0.0f), 1.0f);
  *a2 = fmin(fmax(c2, 0.0f), 1.0f);
}

/* The colored-pencil paper's three steps: the colour's luminance and separation moved linearly from the
 * region's ranges into the gamut's, then projected onto the gamut along Y x S. */
PASTEL_HOT_FN void PASTEL_NAMED(pastel_map_to_gamut)(pastel_duotone_T g, pastel_ranges_T source, pastel_ranges_T target,
                                                     pastel_vec3_T c, PASTEL_REAL* a1, PASTEL_REAL* a2) {
  const PASTEL_REAL y = PASTEL_NAMED(pastel_remap)(c.y, source.y_lo, source.y_hi, target.y_lo, target.y_hi);
  const PASTEL_REAL s = PASTEL_NAMED(pastel_remap)(PASTEL_NAMED(pastel_dot)(c, g.separation), source.s_lo, source.s_hi,
                                                   target.s_lo, target.s_hi);
  PASTEL_NAMED(pastel_duotone_densities)(g, y, s, a1, a2);
}

/* The cube root of t > 0: a third of its bits as the first guess (within 3.5%), then three Newton steps
 * (each squares the relative error: float precision). Arithmetic only: the colour search takes three for
 * every colour it scores, and with exp2(log2(t) / 3) its kernel took 1.47 times as long. */
PASTEL_HOT_FN PASTEL_REAL PASTEL_NAMED(pastel_cube_root)(PASTEL_REAL t) {
  PASTEL_REAL y = PASTEL_AS_REAL(PASTEL_AS_INT(t) / 3 + 709921077);
  y = y - (y * y * y - t) / (3.0f * y * y);
  y = y - (y * y * y - t) / (3.0f * y * y);
  return y - (y * y * y - t) / (3.0f * y * y);
}

/* CIELAB of an XYZ colour, against the white of pastel_linear_to_xyz (D65: 0.9505, 1, 1.089). */
PASTEL_FN PASTEL_REAL PASTEL_NAMED(pastel_lab_f)(PASTEL_REAL t) {
  return t > 0.008856452f ? PASTEL_NAMED(pastel_cube_root)(t) : 7.787037f * t + 16.0f / 116.0f;
}
PASTEL_FN pastel_vec3_T PASTEL_NAMED(pastel_xyz_to_lab)(pastel_vec3_T c) {
  const PASTEL_REAL fx = PASTEL_NAMED(pastel_lab_f)(c.x / 0.9505f), fy = PASTEL_NAMED(pastel_lab_f)(c.y),
                    fz = PASTEL_NAMED(pastel_lab_f)(c.z / 1.089f);
  return PASTEL_NAMED(pastel_vec3_make)(116.0f * fy - 16.0f, 500.0f * (fx - fy), 200.0f * (fy - fz));
}

/* The squared CIE94 difference (graphic-arts weights) of `lab` from the reference colour `reference`: lightness,
 * chroma and hue differences, the last two divided by 1 + 0.045 C and 1 + 0.015 C of the reference, so a
 * given shift counts less in a saturated colour, as the eye weighs it (CIEDE2000's main terms, without trig). */
PASTEL_FN PASTEL_REAL PASTEL_NAMED(pastel_delta_e94_squared)(pastel_vec3_T reference, pastel_vec3_T lab) {
  const PASTEL_REAL c_ref = sqrt(reference.y * reference.y + reference.z * reference.z);
  const PASTEL_REAL c = sqrt(lab.y * lab.y + lab.z * lab.z);
  const PASTEL_REAL dl = reference.x - lab.x, dc = c_ref - c, da = reference.y - lab.y, db = reference.z - lab.z;
  const PASTEL_REAL dh_squared = fmax(da * da + db * db - dc * dc, 0.0f);
  const PASTEL_REAL sc = 1.0f + 0.045f * c_ref, sh = 1.0f + 0.015f * c_ref;
  return dl * dl + dc * dc / (sc * sc) + dh_squared / (sh * sh);
}

/* A gamut's primaries in CIELAB, for the error below. */
typedef struct {
  pastel_vec3_T l0, l1, l2, l12;
} pastel_duotone_lab_T;

/* How far, against a colour `reference` (CIELAB), a drawing of the gamut's primaries at densities (a1, a2)
 * looks when seen low-passed over 1 / variance_weight pixels: the root of the squared CIE94 difference of its
 * Neugebauer colour plus the weight times the CIELAB variance of strokes that cover a pixel or not. Weight 0
 * judges the low-passed drawing only; a positive one penalizes pairs that match a colour only on average. */
PASTEL_HOT_FN PASTEL_REAL PASTEL_NAMED(pastel_lowpass_error)(pastel_duotone_T g, pastel_duotone_lab_T lab,
                                                             PASTEL_REAL a1, PASTEL_REAL a2, pastel_vec3_T reference,
                                                             float variance_weight) {
  const pastel_vec3_T p = PASTEL_NAMED(pastel_xyz_to_lab)(PASTEL_NAMED(pastel_neugebauer)(g, a1, a2));
  PASTEL_REAL squared = PASTEL_NAMED(pastel_delta_e94_squared)(reference, p);
  if (variance_weight > 0.0f) {
    const pastel_vec3_T d0 = PASTEL_NAMED(pastel_sub)(lab.l0, p), d1 = PASTEL_NAMED(pastel_sub)(lab.l1, p),
                        d2 = PASTEL_NAMED(pastel_sub)(lab.l2, p), d12 = PASTEL_NAMED(pastel_sub)(lab.l12, p);
    const PASTEL_REAL variance = (1.0f - a1) * (1.0f - a2) * PASTEL_NAMED(pastel_dot)(d0, d0) +
                                 a1 * (1.0f - a2) * PASTEL_NAMED(pastel_dot)(d1, d1) +
                                 (1.0f - a1) * a2 * PASTEL_NAMED(pastel_dot)(d2, d2) +
                                 a1 * a2 * PASTEL_NAMED(pastel_dot)(d12, d12);
    squared += variance_weight * variance;
  }
  return sqrt(squared);
}

#undef pastel_vec3_T
#undef pastel_duotone_T
#undef pastel_ranges_T
#undef pastel_duotone_lab_T
#undef PASTEL_REAL
#undef PASTEL_INT
#undef PASTEL_NAMED
#undef PASTEL_AS_INT
#undef PASTEL_AS_REAL
