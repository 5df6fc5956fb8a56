/* The device's own limits, for the performance report: streaming bandwidth (a copy) and arithmetic
 * throughput (independent multiply-add chains), each kernel's cost exact by construction; and a reader slow
 * on purpose, for the executor's tests. */

__kernel void stream_copy(__global const float4* source, __global float4* target, int count) {
  const int i = get_global_id(0);
  if (i < count) target[i] = source[i];
}

/* 4 chains of float8 per work-item, `rounds` fused multiply-adds each: 64 flops a round. */
__kernel void multiply_add_chains(int rounds, float a, float b, __global float* out) {
  const float seed = (float)get_global_id(0) * 1e-6f;
  float8 x0 = (float8)(seed), x1 = (float8)(seed + 0.25f), x2 = (float8)(seed + 0.5f), x3 = (float8)(seed + 0.75f);
  for (int r = 0; r < rounds; ++r) {
    x0 = fma(x0, (float8)(a), (float8)(b));
    x1 = fma(x1, (float8)(a), (float8)(b));
    x2 = fma(x2, (float8)(a), (float8)(b));
    x3 = fma(x3, (float8)(a), (float8)(b));
  }
  const float8 s = x0 + x1 + x2 + x3;
  out[get_global_id(0)] = s.s0 + s.s1 + s.s2 + s.s3 + s.s4 + s.s5 + s.s6 + s.s7;
}

/* Copies `source` slowly: each item first spins through `spin` dependent steps (the executor's tests need a
   reader that is still running when later commands are enqueued). */
__kernel void slow_copy(__global const float* source, __global float* target, int count, int spin) {
  const int i = get_global_id(0);
  if (i >= count) return;
  float chain = 0.0f;
  for (int k = 0; k < spin; ++k) chain = chain * 0.999f + 1e-7f;
  target[i] = source[i] + (chain > 1e30f ? 1.0f : 0.0f);
}
