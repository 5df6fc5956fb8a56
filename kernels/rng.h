/* The counter-based generator every random choice goes through, shared word for word by the kernels (the
 * program cache prepends this file) and the host (pipeline/rng.hpp includes it): a value depends only on
 * (seed, stream, counter), never on work-group size, thread count or device. */
#ifdef __OPENCL_VERSION__
/* Fused multiply-adds would round differently from the C++ oracles. */
#pragma OPENCL FP_CONTRACT OFF
#define PASTEL_FN
#else
#define PASTEL_FN inline
#endif

/* Streams: one per kind of random choice, so adding a choice never shifts the others. */
#define PASTEL_STREAM_DART_CANDIDATE 1u
#define PASTEL_STREAM_DART_ANGLE 2u
#define PASTEL_STREAM_DART_GAMMA 3u
#define PASTEL_STREAM_DART_COORDINATE 4u
#define PASTEL_STREAM_PAPER 5u
#define PASTEL_STREAM_PENCIL_NOISE 6u
#define PASTEL_STREAM_REGION_ANGLE 7u
#define PASTEL_STREAM_DETAIL_NOISE 8u

/* A 32-bit avalanche mix (the "lowbias32" constants). */
PASTEL_FN uint pastel_mix(uint x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

PASTEL_FN uint pastel_hash(uint seed, uint stream, uint counter) {
  return pastel_mix(pastel_mix(pastel_mix(seed ^ 0x9e3779b9u) ^ stream) + counter);
}

/* Uniform in the open interval (0, 1), 24 bits. */
PASTEL_FN float pastel_uniform(uint seed, uint stream, uint counter) {
  return ((float)(pastel_hash(seed, stream, counter) >> 8) + 0.5f) * (1.0f / 16777216.0f);
}
