/* The fast thick filter: eq. 4 rebuilt from running sums along discretized directions.
 *
 * Each of K directions φ_k = kπ/K gets one box per pixel, a parallelogram whose long sides run
 * along a digital line of slope tan φ_k and whose short sides are axis-parallel (vertical for lines closer
 * to horizontal, horizontal otherwise). That shape is separable: an axis-parallel box (`column_box` or
 * `row_box`, shared by every direction with the same axis and radius) followed by a running sum along the
 * digital lines (`oriented_accumulate`), so its cost does not depend on S or T. The bilateral weight
 * G_σ2(|I(x) - I(y)|) is a sum over BINS Gaussians at fixed intensity levels (pipeline/bilateral_levels.hpp):
 * every sample is weighted once per level, and each pixel mixes the levels with its own least-squares
 * coefficients. A pixel's angular samples θx + θ_j fall between two directions and are split between them
 * linearly.
 *
 * Channels per level (PLANE): the premultiplied noise of every layer (d c, d), then the weight itself. With
 * -D MONOCHROME (charcoal, whose colours are grey: c's three components equal) a layer keeps (d c.x, d), and
 * the filtered colour is that grey again, the same values with 5/9 of the channels (a third fewer bytes
 * streamed per direction).
 * `boxed` holds a pixel's CHANNELS values together, as halves: the running sums stream them once per
 * direction, so their size is the filter's memory traffic, and a half's relative error (5e-4) averages
 * out over the 2S'+1 values summed. */

#ifdef MONOCHROME
#define LAYER_VALUES 2
#else
#define LAYER_VALUES 4
#endif
#define PLANE (LAYER_VALUES * LAYERS + 1)
#define CHANNELS (BINS * PLANE)
#define VECTORS ((CHANNELS + 7) / 8)
#define CHUNK 32
#define PREFETCH_STEPS 16
#define COLUMN_PREFETCH_ROWS 4

/* Every pixel's CHANNELS values, zero-padded to VECTORS float8, once: the cross boxes of all directions
 * read them. The level weights G(b h - I) follow a geometric recurrence: two exps instead of BINS, taken for
 * the work-item's 8 pixels at once as float8 (PoCL's scalar exp took most of the kernel's time). The LAYERS
 * layers are those from noise[first] on, `layer_stride` apart. */
__kernel void weighted_samples(__global const float4* noise, int first, __global const float* luma, int pixels,
                               int layer_stride, float inverse_two_sigma_squared, __global half* weighted) {
  const int first_pixel = 8 * (int)get_global_id(0);
  if (first_pixel >= pixels) return;
  const float h = 1.0f / (float)(BINS - 1);
  float intensity[8];
  for (int lane = 0; lane < 8; ++lane) intensity[lane] = luma[min(first_pixel + lane, pixels - 1)];
  const float8 lane_intensity = vload8(0, intensity);
  float first_weight[8], first_ratio[8];
  vstore8(exp(-lane_intensity * lane_intensity * inverse_two_sigma_squared), 0, first_weight);
  vstore8(exp((2.0f * lane_intensity * h - h * h) * inverse_two_sigma_squared), 0, first_ratio);
  const float ratio_step = exp(-2.0f * h * h * inverse_two_sigma_squared);
  for (int lane = 0; lane < min(8, pixels - first_pixel); ++lane) {
    const int i = first_pixel + lane;
    float values[8 * VECTORS];
    float w = first_weight[lane];
    float ratio = first_ratio[lane];
    for (int b = 0; b < BINS; ++b) {
      for (int l = 0; l < LAYERS; ++l) {
        const float4 weighted = w * noise[first + l * layer_stride + i];
#ifdef MONOCHROME
        vstore2(weighted.xw, 0, values + b * PLANE + 2 * l);
#else
        vstore4(weighted, 0, values + b * PLANE + 4 * l);
#endif
      }
      values[b * PLANE + LAYER_VALUES * LAYERS] = w;
      w *= ratio;
      ratio *= ratio_step;
    }
    for (int c = CHANNELS; c < 8 * VECTORS; ++c) values[c] = 0.0f;
    for (int v = 0; v < VECTORS; ++v) STREAM_HALF8(vload8(v, values), i * VECTORS + v, weighted);
  }
}

/* Box of radius `radius` along each row of the weighted samples, one work-item per row. The loops over a
 * pixel's vectors are unrolled so that the sums stay in registers: kept in memory, each step's add waited on
 * the last one's store. */
__kernel void row_box(__global const half* weighted, int width, int height, int radius, __global half* boxed) {
  const int y = get_global_id(0);
  if (y >= height) return;
  const int first = y * width;
  float8 sum[VECTORS];
#pragma unroll
  for (int v = 0; v < VECTORS; ++v) sum[v] = (float8)(0.0f);
  for (int x = 0; x < min(radius, width); ++x) {
#pragma unroll
    for (int v = 0; v < VECTORS; ++v) sum[v] += vload_half8((first + x) * VECTORS + v, weighted);
  }
  for (int x = 0; x < width; ++x) {
    if (x + radius < width) {
#pragma unroll
      for (int v = 0; v < VECTORS; ++v) sum[v] += vload_half8((first + x + radius) * VECTORS + v, weighted);
    }
#pragma unroll
    for (int v = 0; v < VECTORS; ++v) STREAM_HALF8(sum[v], (first + x) * VECTORS + v, boxed);
    if (x - radius >= 0) {
#pragma unroll
      for (int v = 0; v < VECTORS; ++v) sum[v] -= vload_half8((first + x - radius) * VECTORS + v, weighted);
    }
  }
}

/* Box of radius `radius` along the columns, one work-item per COLUMN_STRIP neighbouring columns: each step
 * down reads and writes a strip's pixels together, one contiguous run, where a column alone would jump a
 * whole row per pixel (three times slower, measured). The loops over the strip's columns and a pixel's vectors
 * are unrolled, a column past the image's edge skipped inside them, so that no sum is an array element indexed
 * at run time (a fifth to a third faster than loops to `columns`). */
__kernel void column_box(__global const half* weighted, int width, int height, int radius, __global half* boxed) {
  const int x0 = COLUMN_STRIP * (int)get_global_id(0);
  if (x0 >= width) return;
  const int columns = min(COLUMN_STRIP, width - x0);
  float8 sum[COLUMN_STRIP * VECTORS];
#pragma unroll
  for (int j = 0; j < COLUMN_STRIP * VECTORS; ++j) sum[j] = (float8)(0.0f);
  for (int y = 0; y < min(radius, height); ++y) {
#pragma unroll
    for (int c = 0; c < COLUMN_STRIP; ++c) {
      if (c < columns) {
#pragma unroll
        for (int v = 0; v < VECTORS; ++v) sum[c * VECTORS + v] += vload_half8((y * width + x0 + c) * VECTORS + v, weighted);
      }
    }
  }
  for (int y = 0; y < height; ++y) {
    const bool enters = y + radius < height, leaves = y - radius >= 0;
    /* A step down jumps a whole row, which the hardware prefetcher does not follow: the strip's entering row
     * is asked for COLUMN_PREFETCH_ROWS rows early (with the streaming stores, 23 -> 12 ms at 1024x678). */
    const int ahead = min(y + radius + COLUMN_PREFETCH_ROWS, height - 1);
    __global const uchar* entering = (__global const uchar*)(weighted + (ahead * width + x0) * VECTORS * 8);
    for (int b = 0; b < columns * VECTORS * 16; b += 64) PREFETCH_READ(entering + b);
#pragma unroll
    for (int c = 0; c < COLUMN_STRIP; ++c) {
      if (c < columns) {
        const int below = (y + radius) * width + x0 + c;
        const int above = (y - radius) * width + x0 + c;
        if (enters) {
#pragma unroll
          for (int v = 0; v < VECTORS; ++v) sum[c * VECTORS + v] += vload_half8(below * VECTORS + v, weighted);
        }
#pragma unroll
        for (int v = 0; v < VECTORS; ++v) STREAM_HALF8(sum[c * VECTORS + v], (y * width + x0 + c) * VECTORS + v, boxed);
        if (leaves) {
#pragma unroll
          for (int v = 0; v < VECTORS; ++v) sum[c * VECTORS + v] -= vload_half8(above * VECTORS + v, weighted);
        }
      }
    }
  }
}

/* How much of each pixel's angular sum lands on each direction (planar, one plane per direction): the exact
 * filter's samples θ_j (evenly spaced over [-τ, τ], weight G_σ1(θ_j)) at θx + θ_j, each split linearly
 * between the two nearest directions; directions are axial (φ and φ + π are the same box). angles[row *
 * MAX_ANGLES + j] = (θ_j, G_σ1(θ_j)) for the pixel's stroke row, from the host. Zero outside the (S, T)
 * group. A work-item takes 8 consecutive pixels as float8 lanes, so that the atan2, the splits and each
 * plane's stores are vector instructions: a lane outside the group, past its row's samples or past the
 * image adds weight 0. (PoCL calls a scalar atan2 and converts a scalar half in software; per lane, the
 * splits' stores to a lane-chosen plane kept them scalar too.) share_masks holds a bit a pixel a direction
 * (byte first / 8 of each plane of (pixels + 7) / 8 for the work-item's lanes): set where the share's half is
 * nonzero. */
__kernel void direction_shares(__global const float2* direction, __global const uchar* param_labels,
                               __global const float8* strokes, int pixels, int group_along, int group_across,
                               int orientations, __constant float2* angles, __constant int* angle_counts,
                               __global half* shares, __global uchar* share_masks) {
  const int first = 8 * (int)get_global_id(0);
  if (first >= pixels) return;
  const int lanes = min(8, pixels - first);
  float dx[8], dy[8];
  int rows[8], counts[8];
  int most = 0;
  for (int lane = 0; lane < 8; ++lane) {
    const int i = first + min(lane, lanes - 1);
    const float2 dir = direction[i];
    dx[lane] = dir.x;
    dy[lane] = dir.y;
    rows[lane] = param_labels[i];
    const float8 stroke = strokes[rows[lane]];
    const bool in_group = lane < lanes && (int)stroke.s2 == group_along && (int)stroke.s3 == group_across;
    counts[lane] = in_group ? angle_counts[rows[lane]] : 0;
    most = max(most, counts[lane]);
  }
  const float per_radian = (float)orientations / M_PI_F;
  const float8 base = atan2(vload8(0, dy), vload8(0, dx)) * per_radian;
  float8 share[MAX_ORIENTATIONS];
  for (int k = 0; k < orientations; ++k) share[k] = (float8)(0.0f);
  for (int a = 0; a < most; ++a) {
    float theta[8], weight[8];
    for (int lane = 0; lane < 8; ++lane) {
      const float2 angle = a < counts[lane] ? angles[rows[lane] * MAX_ANGLES + a] : (float2)(0.0f);
      theta[lane] = angle.x;
      weight[lane] = angle.y;
    }
    float8 u = base + vload8(0, theta) * per_radian;
    u -= (float)orientations * floor(u / (float)orientations);
    const int8 lower = min(convert_int8(u), orientations - 1);
    const int8 upper = select(lower + 1, (int8)(0), lower + 1 == orientations);
    const float8 f = u - convert_float8(lower);
    const float8 w = vload8(0, weight);
    const float8 below = (1.0f - f) * w;
    const float8 above = f * w;
    for (int k = 0; k < orientations; ++k) {
      share[k] += select((float8)(0.0f), below, lower == k);
      share[k] += select((float8)(0.0f), above, upper == k);
    }
  }
  /* A share rounds to a nonzero half (to nearest, ties to even) exactly where it exceeds 2^-25. */
  const int mask_plane = (pixels + 7) / 8;
  const uint8 lane_bits = (uint8)(1, 2, 4, 8, 16, 32, 64, 128) & (uint8)((1u << lanes) - 1u);
  for (int k = 0; k < orientations; ++k) {
    const uint8 set = as_uint8(share[k] > 0x1p-25f) & lane_bits;
    const uint4 a = set.lo | set.hi;
    const uint2 b = a.lo | a.hi;
    share_masks[k * mask_plane + first / 8] = (uchar)(b.x | b.y);
  }
  if (lanes == 8) {
    for (int k = 0; k < orientations; ++k) vstore_half8(share[k], 0, shares + k * pixels + first);
  } else {
    for (int k = 0; k < orientations; ++k) {
      float values[8];
      vstore8(share[k], 0, values);
      for (int lane = 0; lane < lanes; ++lane) vstore_half(values[lane], k * pixels + first + lane, shares);
    }
  }
}

/* Running sum of `boxed` over 2·half_length + 1 steps of the digital lines minor = line + round((major +
 * major_origin) · slope), one work-item per line; major is x when x_major, else y, and major_origin puts a
 * band's rows at their place in the image, so every band draws the same lines (steps from first_step on:
 * the direction's line_steps, below, for its majors). At each pixel with a share
 * of direction k the sum is sliced at the pixel's intensity and added to acc (PLANE values a pixel),
 * weighted by the share and by count_scale (the exact box's sample count over this box's). */
__kernel void oriented_accumulate(__global const half* boxed, __global const float* luma,
                                  __global const half* shares, int width, int height, int x_major, float slope,
                                  int major_origin, __global const int2* steps, int first_step, int first_line,
                                  int half_length, int k, float count_scale, __constant float* coefficients,
                                  __global const uchar* share_masks, __global float* acc) {
  const int line = first_line + (int)get_global_id(0);
  const int majors = x_major ? width : height;
  const int minors = x_major ? height : width;
  const int pixels = width * height;
  int lo = 0;
  int hi = majors - 1;
  if (slope != 0.0f) {
    // Clamped before the conversion: a shallow slope puts these far outside the int range.
    const float a = ((float)(-line) - 0.5f) / slope - (float)major_origin;
    const float b = ((float)(minors - 1 - line) + 0.5f) / slope - (float)major_origin;
    lo = max(lo, (int)clamp(floor(fmin(a, b)), -2.0f, (float)majors) - 1);
    hi = min(hi, (int)clamp(ceil(fmax(a, b)), -2.0f, (float)majors) + 1);
  }
  if (lo > hi) return;
  /* Every loop over a pixel's vectors is unrolled, so that the sums stay in registers. */
  float8 sum[VECTORS];
  /* Every line of a direction takes the same steps: line_steps[m] = (the pixel at major m less the line's
   * first, the minor offset round((m + major_origin) slope)), from the host, so that a position costs a load
   * and an add where its rounding and pixel index took a dozen instructions, five times a step. */
  __global const int2* line_steps = steps + first_step;
  const int line_start = x_major ? line * width : line;
#define PIXEL_AT(m) (line_start + line_steps[m].x)
#define MINOR_AT(m) (line + line_steps[m].y)
/* A sloped or vertical line leaves its row every few steps, which the hardware prefetcher does not follow,
 * and a step is too long for out-of-order execution to reach the next miss by itself: the sample entering
 * the window and the pixel's own values are asked for PREFETCH_STEPS steps early (2-3x faster a direction
 * on PoCL, measured), and so are the samples of a window being rebuilt (a further 7%). A pixel's samples span
 * VECTORS half8, up to three cache lines. */
#define PREFETCH_SAMPLE(m)                                                                                 \
  {                                                                                                        \
    __global const uchar* bytes_ =                                                                         \
        (__global const uchar*)(boxed + clamp(PIXEL_AT(m), 0, pixels - 1) * VECTORS * 8);                \
    for (int b_ = 0; b_ < VECTORS * 16; b_ += 64) PREFETCH_READ(bytes_ + b_);                              \
    PREFETCH_READ(bytes_ + VECTORS * 16 - 1);                                                              \
  }
#define PREFETCH_STEP(m)                                                                                   \
  {                                                                                                        \
    PREFETCH_SAMPLE(min((m) + half_length + PREFETCH_STEPS, hi))                                           \
    const int pixel_ = clamp(PIXEL_AT(min((m) + PREFETCH_STEPS, hi)), 0, pixels - 1);                     \
    PREFETCH_WRITE(acc + pixel_ * PLANE);                                                                  \
    PREFETCH_WRITE(acc + pixel_ * PLANE + PLANE - 1);                                                      \
    PREFETCH_READ(luma + pixel_);                                                                          \
    PREFETCH_READ(shares + k * pixels + pixel_);                                                           \
  }
#define ADD_SAMPLE(m, op)                                                                     \
  {                                                                                           \
    const int n_ = MINOR_AT(m);                                                               \
    if (n_ >= 0 && n_ < minors) {                                                             \
      const int i_ = PIXEL_AT(m);                                                             \
      _Pragma("unroll") for (int v = 0; v < VECTORS; ++v) sum[v] op vload_half8(i_ * VECTORS + v, boxed); \
    }                                                                                         \
  }
  /* Most pixels have no share of a given direction: the line is walked in chunks, a chunk without one
   * is skipped, and the window is rebuilt where a needed chunk follows a skipped one. */
  /* Whether a pixel has a share of direction k is a bit of share_masks (direction_shares): a walk tests every
   * pixel it passes in a plane of a bit a pixel, which stays in cache where the shares' plane did not, and
   * converts only the shares it uses. */
  __global const uchar* mask = share_masks + k * ((pixels + 7) / 8);
#define HAS_SHARE(i) ((mask[(i) >> 3] >> ((i)&7)) & 1)
  bool window_valid = false;
  for (int start = lo; start <= hi; start += CHUNK) {
    const int end = min(start + CHUNK - 1, hi);
    bool needed = false;
    for (int m = start; m <= end && !needed; ++m) {
      const int n = MINOR_AT(m);
      needed = n >= 0 && n < minors && HAS_SHARE(PIXEL_AT(m));
    }
    if (!needed) {
      window_valid = false;
      continue;
    }
    if (!window_valid) {
#pragma unroll
      for (int v = 0; v < VECTORS; ++v) sum[v] = (float8)(0.0f);
      for (int m = max(lo, start - half_length); m < min(start + half_length, hi + 1); ++m) {
        PREFETCH_SAMPLE(min(m + PREFETCH_STEPS, hi))
        ADD_SAMPLE(m, +=)
      }
      /* The walk's own prefetches for its first PREFETCH_STEPS steps. */
      for (int m = start - PREFETCH_STEPS; m < start; ++m) PREFETCH_STEP(m)
      window_valid = true;
    }
    float pending[CHUNK * PLANE];
    int pending_pixel[CHUNK];
    int pending_count = 0;
    for (int m = start; m <= end; ++m) {
      PREFETCH_STEP(m)
      if (m + half_length <= hi) ADD_SAMPLE(m + half_length, +=)
      const int n = MINOR_AT(m);
      if (n >= 0 && n < minors) {
        const int i = PIXEL_AT(m);
        if (HAS_SHARE(i)) {
          const float share = count_scale * vload_half(k * pixels + i, shares);
          /* A copy, so that `sum` itself never has its address taken and stays in registers. */
          float values[8 * VECTORS];
#pragma unroll
          for (int v = 0; v < VECTORS; ++v) vstore8(sum[v], v, values);
          const float u = clamp(luma[i], 0.0f, 1.0f) * (float)COEFFICIENT_STEPS;
          const int row = min((int)u, COEFFICIENT_STEPS - 1);
          const float f = u - (float)row;
          float mixed[PLANE];
          for (int c = 0; c < PLANE; ++c) mixed[c] = 0.0f;
          for (int b = 0; b < BINS; ++b) {
            const float a = share * mix(coefficients[row * BINS + b], coefficients[(row + 1) * BINS + b], f);
            for (int c = 0; c < PLANE; ++c) mixed[c] += a * values[b * PLANE + c];
          }
          for (int c = 0; c < PLANE; ++c) pending[pending_count * PLANE + c] = mixed[c];
          pending_pixel[pending_count++] = i;
        }
      }
      if (m - half_length >= lo) ADD_SAMPLE(m - half_length, -=)
    }
    /* The chunk's additions to acc in one tight loop: their loads are independent, so their cache misses
     * overlap instead of each waiting behind a step of the walk. */
    for (int p = 0; p < pending_count; ++p)
      for (int c = 0; c < PLANE; ++c) acc[pending_pixel[p] * PLANE + c] += pending[p * PLANE + c];
  }
#undef HAS_SHARE
#undef ADD_SAMPLE
#undef PREFETCH_STEP
#undef PREFETCH_SAMPLE
#undef PIXEL_AT
#undef MINOR_AT
}

/* (C, D) per layer from the accumulated premultiplied sums (PLANE a pixel), as the exact filter writes them:
 * `count` pixels of the band from `first` on, to the image from `target` on. */
__kernel void oriented_normalize(__global const float* acc, int first, int count, int target, int pixels,
                                 __global float4* filtered) {
  const int n = get_global_id(0);
  if (n >= count) return;
  const int i = first + n;
  const float total = acc[i * PLANE + LAYER_VALUES * LAYERS];
  for (int l = 0; l < LAYERS; ++l) {
#ifdef MONOCHROME
    const float2 grey = vload2(0, acc + i * PLANE + 2 * l);
    const float4 sum = (float4)(grey.x, grey.x, grey.x, grey.y);
#else
    const float4 sum = vload4(0, acc + i * PLANE + 4 * l);
#endif
    const float4 m = total > 0.0f ? sum / total : (float4)(0.0f);
    const float3 c = m.w > 1e-6f ? m.xyz / m.w : (float3)(0.0f);
    filtered[l * pixels + target + n] = (float4)(c, m.w);
  }
}
