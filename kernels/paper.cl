/* The paper's height field (pastel paper §5). */

/* Value noise on a lattice of `scale` pixels, smoothstep-interpolated, from the seeded hash. */
inline float lattice_value(uint seed, uint octave, int ix, int iy) {
  return pastel_uniform(seed, PASTEL_STREAM_PAPER, pastel_mix(octave * 0x632be5abu ^ (uint)ix) ^ ((uint)iy * 0x85ebca6bu));
}

/* One octave's lattice values: lattice[v * lattice_width + u] is the value at lattice point (u, v). The pixels
 * of the paper read them from this table, a few hashes per lattice point instead of four per pixel. */
__kernel void paper_lattice(uint seed, uint octave, int lattice_width, int lattice_height, __global float* lattice) {
  const int u = get_global_id(0);
  const int v = get_global_id(1);
  if (u >= lattice_width || v >= lattice_height) return;
  lattice[v * lattice_width + u] = lattice_value(seed, octave, u, v);
}

/* Value noise on a lattice of `scale` pixels at 8 points of a row, smoothstep-interpolated between the table's
 * values. */
inline float8 value_noise(__global const float* lattice, int lattice_width, float8 x, float y, float scale) {
  const float8 gx = x / scale;
  const float gy = y / scale;
  const int8 ix = convert_int8(floor(gx));
  const int iy = (int)floor(gy);
  float8 fx = gx - convert_float8(ix);
  float fy = gy - (float)iy;
  fx = fx * fx * (3.0f - 2.0f * fx);
  fy = fy * fy * (3.0f - 2.0f * fy);
  __global const float* row = lattice + iy * lattice_width;
  float8 top_left, top_right, bottom_left, bottom_right;
  gather_pairs(row, ix, 1, &top_left, &top_right);
  gather_pairs(row + lattice_width, ix, 1, &bottom_left, &bottom_right);
  return mix(mix(top_left, top_right, fx), mix(bottom_left, bottom_right, fx), fy);
}

/* A height field in [0,1] with mean 1/2: fine tooth (about 2 px) over a coarser grain (about 9 px),
 * stretched a little along x as laid paper is; `fine` and `coarse` are the octaves' lattices (paper_lattice:
 * octave 1 at scale 2 over x * 0.8, octave 2 at scale 9 over x * 0.7). 8 pixels of a row a work-item, as
 * float8 lanes: PoCL left the one-pixel form scalar (5.3 against 2.0 ms at 1024x678, medians of 3). */
__kernel void paper_height(int width, int height, __global const float* fine, int fine_width,
                           __global const float* coarse, int coarse_width, __global float* paper) {
  const int x = 8 * (int)get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  /* Lanes past the row's end repeat its last pixel, inside the lattices, and are not written. */
  const float8 column = convert_float8(min(x + (int8)(0, 1, 2, 3, 4, 5, 6, 7), width - 1));
  const float8 f = value_noise(fine, fine_width, column * 0.8f, (float)y, 2.0f);
  const float8 c = value_noise(coarse, coarse_width, column * 0.7f, (float)y, 9.0f);
  float out[8];
  vstore8(0.6f * f + 0.4f * c, 0, out);
  for (int lane = 0; lane < min(8, width - x); ++lane) paper[y * width + x + lane] = out[lane];
}
