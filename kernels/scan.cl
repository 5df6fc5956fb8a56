/* Exclusive prefix sums of uints, exact and the same on any device: each block of `block` values is summed by
 * one work-item (scan_blocks), the block totals by one (exclusive_scan_serial, also used alone for short
 * arrays), and every value then gets its block's offset (add_block_offsets). Boost.Compute's exclusive_scan
 * gave wrong sums on PoCL's "basic" device (a dart count of 1.6e9 from 65536 flags) and builds its programs
 * outside the project's binary cache on every process's first call. */

__kernel void scan_blocks(__global const uint* values, uint count, uint block, __global uint* sums,
                          __global uint* totals) {
  const uint g = get_global_id(0);
  const uint begin = g * block;
  if (begin >= count) return;
  const uint end = min(begin + block, count);
  uint running = 0;
  for (uint i = begin; i < end; ++i) {
    const uint v = values[i];
    sums[i] = running;
    running += v;
  }
  totals[g] = running;
}

__kernel void exclusive_scan_serial(__global uint* values, uint count) {
  uint running = 0;
  for (uint i = 0; i < count; ++i) {
    const uint v = values[i];
    values[i] = running;
    running += v;
  }
}

__kernel void add_block_offsets(__global uint* sums, uint count, uint block, __global const uint* offsets) {
  const uint i = get_global_id(0);
  if (i < count) sums[i] += offsets[i / block];
}
