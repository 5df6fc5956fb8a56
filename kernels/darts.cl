/* Choosing darts from a tiled progressive Poisson-disk set by rank, against a density map.
 *
 * The set covers one TILE x TILE tile with `per_tile` candidates, stored in (cell, rank) order for a grid
 * of cells (cells_per_tile_side to a side); the image is covered by tiles_x x tiles_y copies. Candidate
 * id = tile * per_tile + j.
 * A candidate is kept when its rank is under its region's darts-per-pixel times the tile area, so every
 * kept subset is a prefix of the progressive sequence and stays well spread.
 * strokes[region] = (l, w, S, T, tau, density, darts_per_pixel, reach). */

__kernel void keep_darts(__global const float2* tile_positions, __global const uint* tile_ranks, uint per_tile,
                         int tiles_x, int width, int height, __global const uchar* param_labels,
                         __global const float8* strokes, uint candidates, __global uint* keep) {
  const uint id = get_global_id(0);
  if (id >= candidates) return;
  const uint tile = id / per_tile;
  const uint j = id - tile * per_tile;
  const float2 origin = (float2)((float)((int)tile % tiles_x), (float)((int)tile / tiles_x)) * (float)TILE;
  const float2 p = origin + tile_positions[j];
  uint kept = 0;
  if (p.x < (float)width && p.y < (float)height) {
    const int px = (int)p.x;
    const int py = (int)p.y;
    const float darts_per_pixel = strokes[param_labels[py * width + px]].s6;
    kept = (float)tile_ranks[j] < darts_per_pixel * (float)(TILE * TILE) ? 1u : 0u;
  }
  keep[id] = kept;
}

/* After an exclusive scan of keep[] (with one extra slot holding the total): the ids in order. */
__kernel void compact_darts(__global const uint* keep, __global const uint* slots, uint candidates,
                            __global uint* dart_ids) {
  const uint id = get_global_id(0);
  if (id < candidates && keep[id]) dart_ids[slots[id]] = id;
}

/* The range of kept darts in each image cell: contiguous, because candidates are in (tile, cell, rank) order. */
__kernel void cell_ranges(__global const uint* slots, __global const uint* tile_cell_first, uint per_tile,
                          int tiles_x, int cells_x, int cells_y, int cells_per_tile_side, __global uint2* ranges) {
  const int cx = get_global_id(0);
  const int cy = get_global_id(1);
  if (cx >= cells_x || cy >= cells_y) return;
  const int tile = (cy / cells_per_tile_side) * tiles_x + cx / cells_per_tile_side;
  const int local_cell = (cy % cells_per_tile_side) * cells_per_tile_side + cx % cells_per_tile_side;
  const uint base = (uint)tile * per_tile;
  ranges[cy * cells_x + cx] = (uint2)(slots[base + tile_cell_first[local_cell]], slots[base + tile_cell_first[local_cell + 1]]);
}

/* shape[k] = (cx, cy, cos α, sin α), size[k] = (half length, half width, reach, 0). The angle is the stroke
 * direction at the centre plus a Gaussian perturbation of `jitter` radians. A work-item shapes 8 darts, so
 * that the five transcendental functions are vector calls (PoCL calls scalar ones one at a time). */
__kernel void dart_shapes(__global const uint* dart_ids, uint count, __global const float2* tile_positions,
                          uint per_tile, int tiles_x, int width, __global const uchar* param_labels,
                          __global const float8* strokes, __global const float2* direction, uint seed, float jitter,
                          __global float4* shape, __global float4* size) {
  const uint first = 8u * (uint)get_global_id(0);
  if (first >= count) return;
  const uint lanes = min(8u, count - first);
  float x[8], y[8], dx[8], dy[8], u1[8], u2[8];
  for (uint lane = 0; lane < 8u; ++lane) {
    const uint k = first + min(lane, lanes - 1u);
    const uint id = dart_ids[k];
    const uint tile = id / per_tile;
    const float2 origin = (float2)((float)((int)tile % tiles_x), (float)((int)tile / tiles_x)) * (float)TILE;
    const float2 p = origin + tile_positions[id - tile * per_tile];
    const int pixel = (int)p.y * width + (int)p.x;
    const float8 stroke = strokes[param_labels[pixel]];
    const float2 dir = direction[pixel];
    x[lane] = p.x;
    y[lane] = p.y;
    dx[lane] = dir.x;
    dy[lane] = dir.y;
    u1[lane] = pastel_uniform(seed, PASTEL_STREAM_DART_ANGLE, 2u * id);
    u2[lane] = pastel_uniform(seed, PASTEL_STREAM_DART_ANGLE, 2u * id + 1u);
    if (lane < lanes) size[k] = (float4)(0.5f * stroke.s0, 0.5f * stroke.s1, stroke.s7, 0.0f);
  }
  /* Box-Muller from two uniforms of each dart. */
  const float8 gauss = sqrt(-2.0f * log(vload8(0, u1))) * cos(6.28318530718f * vload8(0, u2));
  const float8 angle = atan2(vload8(0, dy), vload8(0, dx)) + jitter * gauss;
  float c[8], s[8];
  vstore8(cos(angle), 0, c);
  vstore8(sin(angle), 0, s);
  for (uint lane = 0; lane < lanes; ++lane) shape[first + lane] = (float4)(x[lane], y[lane], c[lane], s[lane]);
}
