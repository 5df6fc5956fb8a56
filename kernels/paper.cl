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

/* Value noise on a lattice of `scale` pixels, smoothstep-interpolated between the table's values. */
inline float value_noise(__global const float* lattice, int lattice_width, float x, float y, float scale) {
  const float gx = x / scale;
  const float gy = y / scale;
  const int ix = (int)floor(gx);
  const int iy = (int)floor(gy);
  float fx = gx - (float)ix;
  float fy = gy - (float)iy;
  fx = fx * fx * (3.0f - 2.0f * fx);
  fy = fy * fy * (3.0f - 2.0f * fy);
  __global const float* row = lattice + iy * lattice_width + ix;
  return mix(mix(row[0], row[1], fx), mix(row[lattice_width], row[lattice_width + 1], fx), fy);
}

/* A height field in [0,1] with mean 1/2: fine tooth (about 2 px) over a coarser grain (about 9 px),
 * stretched a little along x as laid paper is; `fine` and `coarse` are the octaves' lattices (paper_lattice:
 * octave 1 at scale 2 over x * 0.8, octave 2 at scale 9 over x * 0.7). */
__kernel void paper_height(int width, int height, __global const float* fine, int fine_width,
                           __global const float* coarse, int coarse_width, __global float* paper) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  const float f = value_noise(fine, fine_width, (float)x * 0.8f, (float)y, 2.0f);
  const float c = value_noise(coarse, coarse_width, (float)x * 0.7f, (float)y, 9.0f);
  paper[y * width + x] = 0.6f * f + 0.4f * c;
}
