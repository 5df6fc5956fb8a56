#pragma once
#include <vector>

#include "pipeline/kubelka_munk.hpp"

namespace pastel {

// One colour standing for `weight` of a region's samples.
struct WeightedColor {
  km::pastel_vec3 xyz;
  km::pastel_vec3 lab;
  float weight = 1.0f;
};

// A region's colour distribution in at most `count` colours, for the pencil search to score a pair over: the
// samples grouped by k-means in CIELAB (centres seeded by farthest-point traversal from the sample nearest the
// mean, so a small highlight or shadow gets its own group; a few Lloyd rounds), each group stood for by its
// member nearest its centre (a colour the region really has) weighted by its size. No more samples than
// `count`: each is its own group. Deterministic: it depends only on the samples and their order.
std::vector<WeightedColor> summarize_colors(const std::vector<km::pastel_vec3>& xyz, int count);

}  // namespace pastel
