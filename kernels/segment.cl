/* Felzenszwalb-Huttenlocher segmentation: edge weights, a stable radix sort, region boundaries.
 *
 * Edge e = 4*p + d joins pixel p = y*width+x to its neighbour in direction d: 0 right, 1 down-right,
 * 2 down, 3 down-left (8-connected, each pair once). Its key is the RGB Euclidean distance (0..255 units)
 * quantized to 1/key_scale and rounded into 24 bits; edges leaving the image get NO_EDGE and sort last.
 * Sorting the keys stably orders edges by (weight, edge index), the documented tie rule. Coarser keys
 * (1/128 of a step in 16 bits) flip near-tied merges that cascade: scikit-image's partition needs ~1/8192. */

#define NO_EDGE 0xffffffu

__kernel void edge_keys(__global const float4* blurred, int width, int height, float key_scale,
                        __global uint* keys, __global uint* ids) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  const int p = y * width + x;
  const int2 offsets[4] = {(int2)(1, 0), (int2)(1, 1), (int2)(0, 1), (int2)(-1, 1)};
  const float4 c = blurred[p];
  for (int d = 0; d < 4; ++d) {
    const int nx = x + offsets[d].x;
    const int ny = y + offsets[d].y;
    uint key = NO_EDGE;
    if (nx >= 0 && nx < width && ny < height) {
      const float4 diff = blurred[ny * width + nx] - c;
      const float d2 = diff.x * diff.x + diff.y * diff.y + diff.z * diff.z;
      key = min((uint)(sqrt(d2) * key_scale + 0.5f), NO_EDGE - 1u);
    }
    keys[4 * p + d] = key;
    ids[4 * p + d] = (uint)(4 * p + d);
  }
}

/* One 8-bit digit pass of an LSD radix sort. Work-item g owns the contiguous chunk g of the input; the
 * histogram is digit-major (hist[digit * groups + g]) so its exclusive scan gives every chunk's start per
 * digit, and walking each chunk in order keeps the sort stable. */
__kernel void radix_histogram(__global const uint* keys, uint count, uint chunk, uint groups, uint shift,
                              __global uint* histogram) {
  const uint g = get_global_id(0);
  if (g >= groups) return;
  uint local_counts[256];
  for (int b = 0; b < 256; ++b) local_counts[b] = 0;
  const uint begin = g * chunk;
  const uint end = min(begin + chunk, count);
  for (uint i = begin; i < end; ++i) local_counts[(keys[i] >> shift) & 255u]++;
  for (int b = 0; b < 256; ++b) histogram[b * groups + g] = local_counts[b];
}

__kernel void radix_scatter(__global const uint* keys_in, __global const uint* ids_in, uint count, uint chunk,
                            uint groups, uint shift, __global const uint* offsets, __global uint* keys_out,
                            __global uint* ids_out) {
  const uint g = get_global_id(0);
  if (g >= groups) return;
  uint next[256];
  for (int b = 0; b < 256; ++b) next[b] = offsets[b * groups + g];
  const uint begin = g * chunk;
  const uint end = min(begin + chunk, count);
  for (uint i = begin; i < end; ++i) {
    const uint key = keys_in[i];
    const uint slot = next[(key >> shift) & 255u]++;
    keys_out[slot] = key;
    ids_out[slot] = ids_in[i];
  }
}

/* A pixel is on a boundary when one of its 4-neighbours has another label. */
__kernel void region_boundaries(__global const uint* labels, int width, int height, __global uchar* boundary) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  const uint l = labels[y * width + x];
  const bool edge = (x > 0 && labels[y * width + x - 1] != l) || (x + 1 < width && labels[y * width + x + 1] != l) ||
                    (y > 0 && labels[(y - 1) * width + x] != l) || (y + 1 < height && labels[(y + 1) * width + x] != l);
  boundary[y * width + x] = edge ? 1 : 0;
}
