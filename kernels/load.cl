/* Decoding an uploaded image into linear-layout float RGBA in [0,1] plus luminance.
 * Specialized by -D: SAMPLE (uchar, ushort or float), CHANNELS (1, 3 or 4), SAMPLE_SCALE (1/max).
 * Colour samples arrive in OpenCV's BGR(A) order. */

__kernel void decode_image(__global const SAMPLE* src, int width, int height, float4 paper,
                           __global float4* rgb, __global float* luma) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  const int i = y * width + x;
  __global const SAMPLE* p = src + (size_t)i * CHANNELS;
  float3 c;
#if CHANNELS == 1
  c = (float3)((float)p[0] * SAMPLE_SCALE);
#else
  c = (float3)((float)p[2], (float)p[1], (float)p[0]) * SAMPLE_SCALE;
#endif
#if CHANNELS == 4
  /* Transparent parts show the paper, as a sheet under a cut-out would. */
  const float alpha = clamp((float)p[3] * SAMPLE_SCALE, 0.0f, 1.0f);
  c = alpha * c + (1.0f - alpha) * paper.xyz;
#endif
  c = clamp(c, 0.0f, 1.0f);
  rgb[i] = (float4)(c, 1.0f);
  luma[i] = 0.299f * c.x + 0.587f * c.y + 0.114f * c.z;
}
