#include "pipeline/color_summary.hpp"

#include <algorithm>
#include <limits>

namespace pastel {

namespace {
float squared_distance(km::pastel_vec3 a, km::pastel_vec3 b) {
  const auto d = km::pastel_sub(a, b);
  return km::pastel_dot(d, d);
}

std::size_t nearest(const std::vector<km::pastel_vec3>& centres, km::pastel_vec3 c) {
  std::size_t best = 0;
  float best_distance = std::numeric_limits<float>::infinity();
  for (std::size_t k = 0; k < centres.size(); ++k) {
    const float d = squared_distance(centres[k], c);
    if (d < best_distance) best_distance = d, best = k;
  }
  return best;
}

// Lloyd rounds after the seeding; the groups of a region's few dozen samples settle within these.
constexpr int kRounds = 4;
}  // namespace

std::vector<WeightedColor> summarize_colors(const std::vector<km::pastel_vec3>& xyz, int count) {
  std::vector<km::pastel_vec3> lab(xyz.size());
  std::transform(xyz.begin(), xyz.end(), lab.begin(), km::pastel_xyz_to_lab);
  std::vector<WeightedColor> summary;
  if (xyz.size() <= static_cast<std::size_t>(std::max(count, 0))) {
    for (std::size_t i = 0; i < xyz.size(); ++i) summary.push_back({xyz[i], lab[i], 1.0f});
    return summary;
  }
  km::pastel_vec3 mean = km::pastel_vec3_make(0, 0, 0);
  for (const auto& c : lab) mean = km::pastel_add(mean, km::pastel_scale(c, 1.0f / static_cast<float>(lab.size())));
  std::vector<km::pastel_vec3> centres{lab[nearest(lab, mean)]};
  std::vector<float> gap(lab.size(), std::numeric_limits<float>::infinity());
  while (centres.size() < static_cast<std::size_t>(count)) {
    for (std::size_t i = 0; i < lab.size(); ++i) gap[i] = std::min(gap[i], squared_distance(lab[i], centres.back()));
    const auto farthest = static_cast<std::size_t>(std::max_element(gap.begin(), gap.end()) - gap.begin());
    if (gap[farthest] == 0.0f) break;  // fewer distinct colours than groups
    centres.push_back(lab[farthest]);
  }
  std::vector<std::size_t> group(lab.size());
  for (int round = 0; round <= kRounds; ++round) {
    for (std::size_t i = 0; i < lab.size(); ++i) group[i] = nearest(centres, lab[i]);
    if (round == kRounds) break;
    std::vector<km::pastel_vec3> sums(centres.size(), km::pastel_vec3_make(0, 0, 0));
    std::vector<float> sizes(centres.size(), 0.0f);
    for (std::size_t i = 0; i < lab.size(); ++i) sums[group[i]] = km::pastel_add(sums[group[i]], lab[i]), sizes[group[i]] += 1;
    for (std::size_t k = 0; k < centres.size(); ++k)
      if (sizes[k] > 0) centres[k] = km::pastel_scale(sums[k], 1.0f / sizes[k]);
  }
  for (std::size_t k = 0; k < centres.size(); ++k) {
    std::size_t medoid = lab.size();
    float size = 0, best = std::numeric_limits<float>::infinity();
    for (std::size_t i = 0; i < lab.size(); ++i) {
      if (group[i] != k) continue;
      size += 1;
      const float d = squared_distance(lab[i], centres[k]);
      if (d < best) best = d, medoid = i;
    }
    if (medoid < lab.size()) summary.push_back({xyz[medoid], lab[medoid], size});
  }
  return summary;
}

}  // namespace pastel
