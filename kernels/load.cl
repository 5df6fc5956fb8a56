/* Decoding an uploaded image into linear-layout float RGBA in [0,1] plus luminance: 1, 3 or 4 channels of
 * uchar, ushort or float samples, as arguments rather than -D defines, so that one program (compiled once)
 * reads every photo. Colour samples arrive in OpenCV's BGR(A) order. */

float read_sample(__global const uchar* src, size_t index, int sample_bytes) {
  if (sample_bytes == 1) return (float)src[index] * (1.0f / 255.0f);
  if (sample_bytes == 2) return (float)((__global const ushort*)src)[index] * (1.0f / 65535.0f);
  return ((__global const float*)src)[index];
}

__kernel void decode_image(__global const uchar* src, int channels, int sample_bytes, int width, int height,
                           float4 paper, __global float4* rgb, __global float* luma) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  const int i = y * width + x;
  const size_t first = (size_t)i * (size_t)channels;
  float3 c;
  if (channels == 1) {
    c = (float3)(read_sample(src, first, sample_bytes));
  } else {
    c = (float3)(read_sample(src, first + 2, sample_bytes), read_sample(src, first + 1, sample_bytes),
                 read_sample(src, first, sample_bytes));
  }
  if (channels == 4) {
    /* Transparent parts show the paper, as a sheet under a cut-out would. */
    const float alpha = clamp(read_sample(src, first + 3, sample_bytes), 0.0f, 1.0f);
    c = alpha * c + (1.0f - alpha) * paper.xyz;
  }
  c = clamp(c, 0.0f, 1.0f);
  rgb[i] = (float4)(c, 1.0f);
  luma[i] = 0.299f * c.x + 0.587f * c.y + 0.114f * c.z;
}
