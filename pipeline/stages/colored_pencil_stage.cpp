#include "pipeline/stages/colored_pencil_stage.hpp"

#include <algorithm>
#include <boost/compute/types/fundamental.hpp>
#include <limits>
#include <memory>

#include "host/error.hpp"
#include "pipeline/color_summary.hpp"
#include "pipeline/kubelka_munk.hpp"
#include "pipeline/stages/stage_util.hpp"

namespace pastel {

namespace {
const ProgramKey kColoredPencilProgram{"colored_pencil.cl", ""};
}  // namespace

ProgramKey KmCompositeStage::program() const {
  return {"colored_pencil.cl", options_.density_is_thickness ? "-DKM_THICKNESS" : ""};
}

namespace scratch = buffers::scratch;

namespace {
km::pastel_vec3 vec(const std::array<float, 3>& c) { return km::pastel_vec3_make(c[0], c[1], c[2]); }

// The search's work: each candidate (region, ordered pair, transparency) the device scores costs its region's
// summary colours there and about two more in the host's choice among them; each region's known score costs
// its colours for each ordered pair of its kNearPencils nearest pencils at each transparency. About 4 s at
// the 1.6e8 a second measured on a 2-core x86 CPU (PoCL; 25 356 672 candidates of 5742 regions, 3.6e8 steps,
// in 2.2 s), and a list of at most 4.3e7 candidates (340 MB) on the host.
constexpr double kMaxSearchWork = 6e8;
constexpr double kMeasuredSearchWorkPerSecond = 1.6e8;
constexpr double kHostWorkPerCandidate = 2.0;
constexpr std::size_t kNearPencils = 3;

// A gamut as the kernels read it (colored_pencil.cl: GAMUT_FLOATS a gamut): the primaries and separation axis, the
// mapping's source and target ranges, the primaries in CIELAB; a float4 each.
void append_gamut_record(std::vector<float>& table, const km::pastel_duotone& g, bool fit_gamut) {
  const auto target = km::pastel_gamut_ranges(g);
  const auto source = fit_gamut ? km::pastel_display_ranges(g) : target;
  const auto lab = km::pastel_gamut_lab(g);
  for (const auto& v : {g.g0, g.g1, g.g2, g.g12, g.separation}) table.insert(table.end(), {v.x, v.y, v.z, 0.0f});
  for (const auto& r : {source, target}) table.insert(table.end(), {r.y_lo, r.y_hi, r.s_lo, r.s_hi});
  for (const auto& v : {lab.l0, lab.l1, lab.l2, lab.l12}) table.insert(table.end(), {v.x, v.y, v.z, 0.0f});
}

// A candidate's error as pair_errors computes it: the weighted mean over the region's colours.
float region_error(const std::vector<WeightedColor>& colors, const km::pastel_duotone& g, bool fit_gamut,
                   float variance_weight) {
  const auto lab = km::pastel_gamut_lab(g);
  const auto target = km::pastel_gamut_ranges(g);
  const auto source = fit_gamut ? km::pastel_display_ranges(g) : target;
  float error = 0.0f, weight = 0.0f;
  for (const auto& c : colors) {
    float a1, a2;
    km::pastel_map_to_gamut(g, source, target, c.xyz, &a1, &a2);
    error += c.weight * km::pastel_lowpass_error(g, lab, a1, a2, c.lab, variance_weight);
    weight += c.weight;
  }
  return weight > 0.0f ? error / weight : 0.0f;
}
}  // namespace

std::vector<BufferSpec> ColorSearchStage::specs(const Blackboard& board) const {
  const std::size_t regions = board.get(board::kRegionCount);
  const std::size_t colours = palette_.pencils.size();
  const std::size_t per_region = colours * colours * options_.transparencies.size();
  const std::size_t candidates =
      std::max<std::size_t>(1, std::min(regions * per_region, options_.candidates_per_launch));
  return {scratch::kPencilPairGamuts.spec(colours * colours * options_.transparencies.size()),
          scratch::kPencilSamples.spec(
              regions *
              static_cast<std::size_t>(std::max(1, std::min(options_.colors_per_region, options_.samples_per_region)))),
          scratch::kPencilCandidates.spec(candidates),
          scratch::kPencilErrors.spec(candidates),
          buffers::kPencilPairs.spec(regions),
          buffers::kPencilGamuts.spec(regions)};
}

ParameterList ColorSearchStage::parameters() const {
  return {{"palette", palette_.name},
          {"colours", std::to_string(palette_.pencils.size())},
          {"transparencies", std::to_string(options_.transparencies.size())}};
}

double ColorSearchStage::known_score_work(std::size_t regions, std::size_t width) const {
  return static_cast<double>(regions) * static_cast<double>(kNearPencils * (kNearPencils - 1)) *
         static_cast<double>(options_.transparencies.size()) * static_cast<double>(width);
}

void ColorSearchStage::refuse_work_beyond_bound(std::size_t regions, std::size_t candidates, std::size_t width) const {
  const double work = known_score_work(regions, width) +
                      static_cast<double>(candidates) * (static_cast<double>(width) + kHostWorkPerCandidate);
  if (work <= kMaxSearchWork) return;
  throw Error(
      "the colored-pencil search would take " + rounded(work, 2) + " steps (" + std::to_string(regions) + " regions, " +
      std::to_string(candidates) + " pairs and transparencies to score over " + std::to_string(width) +
      " colours each; about " + duration_words(work / kMeasuredSearchWorkPerSecond) +
      " on a 2-core CPU); it takes at most " + rounded(kMaxSearchWork, 2) +
      ": use fewer regions (a larger --seg-k or --seg-min-size), a smaller --palette or fewer --transparency values");
}

void ColorSearchStage::run(StageContext& context) {
  const auto regions = context.get(board::kRegionCount);
  const auto& labels = *context.get(board::kLabels);
  const float* rgb = host_view<float>(context, buffers::kRgb, 4 * size_.pixels());
  const int colours = static_cast<int>(palette_.pencils.size());
  const int transparencies = static_cast<int>(options_.transparencies.size());

  // Up to samples_per_region pixels of each region, evenly spaced in raster order, summarized in weighted
  // colours; on the device `width` per region, (X, Y, Z, weight, L, a, b, 0) each, padded with weight 0 so
  // every candidate's loop has the same length (PoCL vectorizes it across work-items only then).
  std::vector<std::vector<std::uint32_t>> members(regions);
  std::vector<std::vector<WeightedColor>> summaries(regions);
  std::vector<km::pastel_vec3> region_lab(regions);
  std::size_t width = 1;
  std::vector<float> samples;
  context.host_work([&] {
    for (std::size_t i = 0; i < labels.size(); ++i) members[labels[i]].push_back(static_cast<std::uint32_t>(i));
    std::vector<km::pastel_vec3> taken;
    for (std::uint32_t r = 0; r < regions; ++r) {
      const std::size_t count = members[r].size();
      const std::size_t take = std::min<std::size_t>(count, static_cast<std::size_t>(options_.samples_per_region));
      taken.clear();
      for (std::size_t k = 0; k < take; ++k) {
        const std::size_t i = members[r][k * count / take];
        taken.push_back(km::pastel_srgb_to_xyz(km::pastel_vec3_make(rgb[4 * i], rgb[4 * i + 1], rgb[4 * i + 2])));
      }
      summaries[r] = summarize_colors(taken, options_.colors_per_region);
      width = std::max(width, summaries[r].size());
      km::pastel_vec3 mean = km::pastel_vec3_make(0, 0, 0);
      for (const auto& c : summaries[r]) mean = km::pastel_add(mean, km::pastel_scale(c.lab, c.weight / static_cast<float>(take)));
      region_lab[r] = mean;
    }
    samples.reserve(8 * width * regions);
    for (const auto& summary : summaries)
      for (std::size_t k = 0; k < width; ++k) {
        const auto& c = summary[std::min(k, summary.size() - 1)];
        samples.insert(samples.end(), {c.xyz.x, c.xyz.y, c.xyz.z, k < summary.size() ? c.weight : 0.0f, c.lab.x, c.lab.y, c.lab.z, 0.0f});
      }
  });
  // Every candidate gamut, (first, second, transparency)-major.
  std::vector<km::pastel_duotone> pair_gamuts;
  std::vector<float> gamuts;
  context.host_work([&] {
    for (int first = 0; first < colours; ++first)
      for (int second = 0; second < colours; ++second)
        for (int t = 0; t < transparencies; ++t) {
          const auto g = km::pastel_pair_gamut(vec(palette_.pencils[first].srgb), vec(palette_.pencils[second].srgb),
                                               options_.transparencies[static_cast<std::size_t>(t)]);
          pair_gamuts.push_back(g);
          append_gamut_record(gamuts, g, options_.fit_gamut);
        }
  });
  upload(context, scratch::kPencilPairGamuts, gamuts);
  upload(context, scratch::kPencilSamples, samples);

  // Each segmentation region takes the pencils of the user row most of its pixels are in.
  std::vector<std::vector<int>> allowed(regions);
  if (options_.region_map) {
    context.host_work([&] {
      for (std::uint32_t r = 0; r < regions; ++r) {
        std::vector<std::size_t> votes(256, 0);
        for (auto i : members[r]) votes[(*options_.region_map)[i]]++;
        const auto row = static_cast<std::size_t>(std::max_element(votes.begin(), votes.end()) - votes.begin());
        if (row < options_.allowed_by_row.size()) allowed[r] = options_.allowed_by_row[row];
      }
    });
  }
  std::vector<km::pastel_vec3> pencil_lab(static_cast<std::size_t>(colours));
  for (int c = 0; c < colours; ++c)
    pencil_lab[c] = km::pastel_xyz_to_lab(km::pastel_srgb_to_xyz(vec(palette_.pencils[c].srgb)));
  const std::size_t per_region = static_cast<std::size_t>(colours) * colours * transparencies;
  // Before any scoring where even the known scores or every pair is too much; after the cut, on what is left.
  if (known_score_work(regions, width) > kMaxSearchWork) refuse_work_beyond_bound(regions, regions * per_region, width);

  // A score is the pair's error plus the hue prior of its two pencils. Each region's candidates are cut to
  // the pairs whose hue prior alone stays under a score some pair is known to reach (the best of the ordered
  // pairs of its three pencils nearest in CIELAB, scored here as the device scores them, with a margin for
  // the two's rounding): no pair cut could have won, so the winner is the exhaustive search's, and the
  // device scores about a quarter of the pairs.
  std::vector<float> hue_cost(regions * static_cast<std::size_t>(colours));
  std::vector<float> bound(regions);
  const auto permitted = [&](std::uint32_t r, int c) {
    const auto& mine = allowed[r];
    return mine.empty() || std::find(mine.begin(), mine.end(), c) != mine.end();
  };
  // Whether the pair (first, second) is in the running for region r, at every transparency.
  const auto in_running = [&](std::uint32_t r, int first, int second) {
    const float* costs = &hue_cost[r * static_cast<std::size_t>(colours)];
    return first != second && permitted(r, first) && permitted(r, second) && costs[first] + costs[second] <= bound[r];
  };
  std::size_t candidate_count = 0;
  context.host_work([&] {
    std::vector<int> nearest;
    for (std::uint32_t r = 0; r < regions; ++r) {
      float* costs = &hue_cost[r * static_cast<std::size_t>(colours)];
      for (int c = 0; c < colours; ++c)
        costs[c] = 0.5f * options_.hue_prior * km::pastel_hue_mismatch(region_lab[r], pencil_lab[c]);
      nearest.clear();
      for (int c = 0; c < colours; ++c)
        if (permitted(r, c)) nearest.push_back(c);
      const auto distance = [&](int c) {
        const auto d = km::pastel_sub(pencil_lab[c], region_lab[r]);
        return km::pastel_dot(d, d);
      };
      const auto kept = std::min(nearest.size(), kNearPencils);
      std::partial_sort(
          nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(kept), nearest.end(),
          [&](int a, int b) { return distance(a) < distance(b) || (distance(a) == distance(b) && a < b); });
      float known = std::numeric_limits<float>::infinity();
      for (std::size_t i = 0; i < kept; ++i)
        for (std::size_t j = 0; j < kept; ++j)
          for (int t = 0; t < transparencies && i != j; ++t) {
            const int first = nearest[i], second = nearest[j];
            const auto& g = pair_gamuts[(static_cast<std::size_t>(first) * colours + second) * transparencies + t];
            known = std::min(known, region_error(summaries[r], g, options_.fit_gamut, options_.variance_weight) +
                                        costs[first] + costs[second]);
          }
      bound[r] = known * 1.01f + 0.01f;
      for (int first = 0; first < colours; ++first)
        for (int second = 0; second < colours; ++second)
          if (in_running(r, first, second)) candidate_count += static_cast<std::size_t>(transparencies);
    }
  });
  refuse_work_beyond_bound(regions, candidate_count, width);
  // (region, gamut) per candidate, gamut = (first * colours + second) * transparencies + t.
  std::vector<cl_uint2> candidates;
  context.host_work([&] {
    candidates.reserve(candidate_count);
    for (std::uint32_t r = 0; r < regions; ++r)
      for (int first = 0; first < colours; ++first)
        for (int second = 0; second < colours; ++second) {
          if (!in_running(r, first, second)) continue;
          for (int t = 0; t < transparencies; ++t)
            candidates.push_back({{r, static_cast<cl_uint>((first * colours + second) * transparencies + t)}});
        }
  });

  // Scored in chunks of candidates; each region's winner, the first minimum in (first, second, transparency)
  // order, updated as its chunks come back.
  const std::size_t chunk = std::max<std::size_t>(1, options_.candidates_per_launch);
  auto kernel = context.kernel(kColoredPencilProgram, "pair_errors");
  std::vector<std::array<int, 3>> winner(regions, std::array<int, 3>{0, 1, 0});
  std::vector<float> winner_score(regions, std::numeric_limits<float>::infinity());
  for (std::size_t begin = 0; begin < candidates.size(); begin += chunk) {
    const std::size_t count = std::min(chunk, candidates.size() - begin);
    context.write(context.buffer(scratch::kPencilCandidates), 0, count * sizeof(cl_uint2), candidates.data() + begin);
    kernel.set_args(context.buffer(scratch::kPencilSamples), static_cast<int>(width),
                    context.buffer(scratch::kPencilCandidates), static_cast<int>(count),
                    context.buffer(scratch::kPencilPairGamuts), options_.variance_weight,
                    context.buffer(scratch::kPencilErrors));
    // Private arrays of 8 lanes a work-item: a fixed group keeps PoCL from putting thousands of them on one
    // thread's stack.
    context.launch(kernel, (count + 7) / 8, 0, 16);
    const auto errors = download<float>(context, scratch::kPencilErrors, count);
    context.host_work([&] {
      for (std::size_t i = 0; i < count; ++i) {
        const std::size_t r = candidates[begin + i].s[0], gamut = candidates[begin + i].s[1];
        const int first = static_cast<int>(gamut / (static_cast<std::size_t>(colours) * transparencies));
        const int second = static_cast<int>(gamut / transparencies % colours);
        const int t = static_cast<int>(gamut % transparencies);
        const float* costs = &hue_cost[r * static_cast<std::size_t>(colours)];
        const float e = errors[i] + costs[first] + costs[second];
        if (e < winner_score[r]) winner_score[r] = e, winner[r] = {first, second, t};
      }
    });
  }

  auto pairs = std::make_shared<std::vector<PencilPair>>(regions);
  std::vector<float> pair_table(4 * static_cast<std::size_t>(regions));
  std::vector<float> gamut_table;
  gamut_table.reserve(buffers::kPencilGamuts.bytes_per_entry / sizeof(float) * regions);
  context.host_work([&] {
    for (std::uint32_t r = 0; r < regions; ++r) {
      const auto [best_first, best_second, best_t] = winner[r];
      const float best = winner_score[r];
      // The winner's total densities order the layers: the denser pencil goes below.
      const float transparency = options_.transparencies[static_cast<std::size_t>(best_t)];
      const auto& g =
          pair_gamuts[(static_cast<std::size_t>(best_first) * colours + best_second) * transparencies + best_t];
      const auto target = km::pastel_gamut_ranges(g);
      const auto source = options_.fit_gamut ? km::pastel_display_ranges(g) : target;
      double total1 = 0, total2 = 0;
      for (const auto& c : summaries[r]) {
        float a1 = 0, a2 = 0;
        km::pastel_map_to_gamut(g, source, target, c.xyz, &a1, &a2);
        total1 += c.weight * a1;
        total2 += c.weight * a2;
      }
      auto& pair = (*pairs)[r];
      pair.swapped = total2 > total1;
      pair.bottom = pair.swapped ? best_second : best_first;
      pair.top = pair.swapped ? best_first : best_second;
      pair.transparency = transparency;
      pair.error = best;
      const std::size_t o = 4 * static_cast<std::size_t>(r);
      pair_table[o] = static_cast<float>(pair.bottom);
      pair_table[o + 1] = static_cast<float>(pair.top);
      pair_table[o + 2] = transparency;
      pair_table[o + 3] = pair.swapped ? 1.0f : 0.0f;
      append_gamut_record(gamut_table, g, options_.fit_gamut);
    }
  });
  upload(context, buffers::kPencilPairs, pair_table);
  upload(context, buffers::kPencilGamuts, gamut_table);
  context.put(board::kPencilPairs, std::shared_ptr<const std::vector<PencilPair>>(pairs));
  context.put(board::kSearchCandidates, static_cast<std::uint64_t>(candidates.size()));
}

std::vector<BufferSpec> PencilDensitiesStage::specs(const Blackboard&) const {
  return {buffers::kToneBottom.spec(size_), buffers::kToneTop.spec(size_)};
}

std::vector<ProgramKey> ColorSearchStage::programs() const { return {kColoredPencilProgram}; }

std::vector<ProgramKey> PencilDensitiesStage::programs() const { return {kColoredPencilProgram}; }

void PencilDensitiesStage::run(StageContext& context) {
  auto kernel = context.kernel(kColoredPencilProgram, "pencil_densities");
  kernel.set_args(context.buffer(buffers::kRgb), context.buffer(buffers::kLabels), static_cast<int>(size_.pixels()),
                  context.buffer(buffers::kPencilGamuts), context.buffer(buffers::kPencilPairs),
                  context.buffer(buffers::kToneBottom), context.buffer(buffers::kToneTop));
  // 8 pixels a work-item, as the search's launch.
  context.launch(kernel, (size_.pixels() + 7) / 8, 0, 16);
}

std::vector<BufferSpec> KmCompositeStage::specs(const Blackboard& board) const {
  const std::size_t regions = board.get(board::kRegionCount);
  return {target_.spec(size_), scratch::kPencilPrimaries.spec(regions), scratch::kPencilPigments.spec(regions)};
}

std::vector<ProgramKey> KmCompositeStage::programs() const { return {program()}; }

void KmCompositeStage::run(StageContext& context) {
  const auto& pairs = *context.get(board::kPencilPairs);
  std::vector<float> primaries, pigments;
  context.host_work([&] {
    const auto& c = options_.paper_color;
    const auto paper = km::pastel_vec3_make(km::pastel_srgb_to_linear(c[0]), km::pastel_srgb_to_linear(c[1]),
                                            km::pastel_srgb_to_linear(c[2]));
    const auto push = [](std::vector<float>& table, km::pastel_vec3 v) { table.insert(table.end(), {v.x, v.y, v.z, 0.0f}); };
    for (const auto& pair : pairs) {
      const auto bottom = km::pastel_km_pigment_from(vec(palette_.pencils[pair.bottom].srgb), pair.transparency);
      const auto top = km::pastel_km_pigment_from(vec(palette_.pencils[pair.top].srgb), pair.transparency);
      const float d = options_.thickness;
      push(primaries, paper);
      push(primaries, km::pastel_km_two_layers(top, 0.0f, bottom, d, paper));
      push(primaries, km::pastel_km_two_layers(top, d, bottom, 0.0f, paper));
      push(primaries, km::pastel_km_two_layers(top, d, bottom, d, paper));
      push(pigments, bottom.k);
      push(pigments, bottom.s);
      push(pigments, top.k);
      push(pigments, top.s);
    }
  });
  upload(context, scratch::kPencilPrimaries, primaries);
  upload(context, scratch::kPencilPigments, pigments);
  auto kernel = context.kernel(program(), "km_composite");
  kernel.set_args(context.buffer(buffers::kLicBottom), context.buffer(buffers::kLicTop),
                  context.buffer(buffers::kPaper), context.buffer(buffers::kLabels), size_.width, size_.height,
                  context.buffer(scratch::kPencilPrimaries), context.buffer(scratch::kPencilPigments),
                  options_.paper_texture, options_.grain, options_.thickness, context.buffer(target_));
  // 8 pixels of a row a work-item.
  context.launch(kernel, static_cast<std::size_t>(size_.width + 7) / 8, static_cast<std::size_t>(size_.height), 16, 1);
}

}  // namespace pastel
