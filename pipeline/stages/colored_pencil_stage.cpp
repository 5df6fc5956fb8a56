#include "pipeline/stages/colored_pencil_stage.hpp"

#include <algorithm>
#include <boost/compute/types/fundamental.hpp>
#include <limits>
#include <memory>

#include "host/error.hpp"
#include "pipeline/kubelka_munk.hpp"
#include "pipeline/stages/stage_util.hpp"

namespace pastel {

namespace {
km::pastel_vec3 vec(const std::array<float, 3>& c) { return km::pastel_vec3_make(c[0], c[1], c[2]); }
}  // namespace

std::vector<BufferSpec> ColorSearchStage::specs(const Blackboard& board) const {
  const std::size_t regions = board.get<std::uint32_t>("region_count");
  const std::size_t colours = palette_.pencils.size();
  const std::size_t candidates = regions * colours * colours * options_.transparencies.size();
  return {{"pencil-pair-gamuts", colours * colours * options_.transparencies.size() * 5 * sizeof(float) * 4},
          {"pencil-samples", regions * static_cast<std::size_t>(options_.samples_per_region) * sizeof(float) * 4},
          {"pencil-region-samples", regions * sizeof(cl_uint) * 2},
          {"pencil-errors", candidates * sizeof(float)},
          {"pencil-pairs", regions * sizeof(float) * 4},
          {"pencil-gamuts", regions * 5 * sizeof(float) * 4}};
}

ParameterList ColorSearchStage::parameters() const {
  return {{"palette", palette_.name},
          {"colours", std::to_string(palette_.pencils.size())},
          {"transparencies", std::to_string(options_.transparencies.size())}};
}

void ColorSearchStage::run(StageContext& context) {
  const auto regions = context.board().get<std::uint32_t>("region_count");
  const auto& labels = *context.board().get<std::shared_ptr<const std::vector<std::uint32_t>>>("labels");
  const auto rgb = download<float>(context, "rgb", 4 * size_.pixels());
  const int colours = static_cast<int>(palette_.pencils.size());
  const int transparencies = static_cast<int>(options_.transparencies.size());

  // Up to samples_per_region pixels of each region, evenly spaced in raster order, as XYZ.
  std::vector<std::vector<std::uint32_t>> members(regions);
  std::vector<float> samples;
  std::vector<cl_uint> region_samples(2 * static_cast<std::size_t>(regions));
  context.host_work([&] {
    for (std::size_t i = 0; i < labels.size(); ++i) members[labels[i]].push_back(static_cast<std::uint32_t>(i));
    for (std::uint32_t r = 0; r < regions; ++r) {
      const std::size_t count = members[r].size();
      const std::size_t take = std::min<std::size_t>(count, static_cast<std::size_t>(options_.samples_per_region));
      region_samples[2 * r] = static_cast<cl_uint>(samples.size() / 4);
      region_samples[2 * r + 1] = static_cast<cl_uint>(take);
      for (std::size_t k = 0; k < take; ++k) {
        const std::size_t i = members[r][k * count / take];
        const auto xyz = km::pastel_srgb_to_xyz(km::pastel_vec3_make(rgb[4 * i], rgb[4 * i + 1], rgb[4 * i + 2]));
        samples.insert(samples.end(), {xyz.x, xyz.y, xyz.z, 0.0f});
      }
    }
  });
  // Every candidate gamut, (first, second, transparency)-major: five float4 (g0, g1, g2, g12, separation).
  std::vector<float> gamuts;
  context.host_work([&] {
    for (int first = 0; first < colours; ++first)
      for (int second = 0; second < colours; ++second)
        for (int t = 0; t < transparencies; ++t) {
          const auto g = km::pastel_pair_gamut(vec(palette_.pencils[first].srgb), vec(palette_.pencils[second].srgb),
                                               options_.transparencies[static_cast<std::size_t>(t)]);
          for (const auto& part : {g.g0, g.g1, g.g2, g.g12, g.separation}) gamuts.insert(gamuts.end(), {part.x, part.y, part.z, 0.0f});
        }
  });
  upload(context, "pencil-pair-gamuts", gamuts);
  upload(context, "pencil-samples", samples);
  upload(context, "pencil-region-samples", region_samples);

  const std::size_t candidates = static_cast<std::size_t>(regions) * colours * colours * transparencies;
  const char* defines = options_.fit_gamut ? "-DFIT_GAMUT" : "";
  auto kernel = context.kernel("colored_pencil.cl", "pair_errors", defines);
  kernel.set_args(context.buffer("pencil-samples"), context.buffer("pencil-region-samples"), static_cast<int>(regions),
                  context.buffer("pencil-pair-gamuts"), colours, transparencies, options_.variance_weight,
                  context.buffer("pencil-errors"));
  context.launch(kernel, candidates);
  const auto errors = download<float>(context, "pencil-errors", candidates);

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
  auto pairs = std::make_shared<std::vector<PencilPair>>(regions);
  std::vector<float> pair_table(4 * static_cast<std::size_t>(regions));
  std::vector<float> gamut_table(20 * static_cast<std::size_t>(regions));
  context.host_work([&] {
    for (std::uint32_t r = 0; r < regions; ++r) {
      const auto& mine = allowed[r];
      const auto permitted = [&](int c) { return mine.empty() || std::find(mine.begin(), mine.end(), c) != mine.end(); };
      float best = std::numeric_limits<float>::infinity();
      int best_first = 0, best_second = 1, best_t = 0;
      // The first minimum in (first, second, transparency) order: ties go to the lowest indices.
      for (int first = 0; first < colours; ++first)
        for (int second = 0; second < colours; ++second)
          for (int t = 0; t < transparencies; ++t) {
            if (first == second || !permitted(first) || !permitted(second)) continue;
            const float e = errors[((static_cast<std::size_t>(r) * colours + first) * colours + second) * transparencies + t];
            if (e < best) best = e, best_first = first, best_second = second, best_t = t;
          }
      // The winner's total densities order the layers: the denser pencil goes below.
      const float transparency = options_.transparencies[static_cast<std::size_t>(best_t)];
      const auto g = km::pastel_pair_gamut(vec(palette_.pencils[best_first].srgb), vec(palette_.pencils[best_second].srgb), transparency);
      const auto target = km::pastel_gamut_ranges(g);
      const auto source = options_.fit_gamut ? km::pastel_display_ranges(g) : target;
      const std::size_t begin = region_samples[2 * r], end = begin + region_samples[2 * r + 1];
      double total1 = 0, total2 = 0;
      for (std::size_t k = begin; k < end; ++k) {
        float a1 = 0, a2 = 0;
        km::pastel_map_to_gamut(g, source, target, km::pastel_vec3_make(samples[4 * k], samples[4 * k + 1], samples[4 * k + 2]), &a1, &a2);
        total1 += a1;
        total2 += a2;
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
      const km::pastel_vec3 parts[5] = {g.g0, g.g1, g.g2, g.g12, g.separation};
      for (int q = 0; q < 5; ++q) {
        const std::size_t at = 20 * static_cast<std::size_t>(r) + 4 * static_cast<std::size_t>(q);
        gamut_table[at] = parts[q].x;
        gamut_table[at + 1] = parts[q].y;
        gamut_table[at + 2] = parts[q].z;
      }
    }
  });
  upload(context, "pencil-pairs", pair_table);
  upload(context, "pencil-gamuts", gamut_table);
  context.board().put("pencil_pairs", std::shared_ptr<const std::vector<PencilPair>>(pairs));
}

std::vector<BufferSpec> PencilDensitiesStage::specs(const Blackboard&) const {
  return {image_buffer("tone-bottom", size_, sizeof(float), View::Gray), image_buffer("tone-top", size_, sizeof(float), View::Gray)};
}

void PencilDensitiesStage::run(StageContext& context) {
  auto kernel = context.kernel("colored_pencil.cl", "pencil_densities", fit_gamut_ ? "-DFIT_GAMUT" : "");
  kernel.set_args(context.buffer("rgb"), context.buffer("labels"), static_cast<int>(size_.pixels()),
                  context.buffer("pencil-gamuts"), context.buffer("pencil-pairs"), context.buffer("tone-bottom"),
                  context.buffer("tone-top"));
  context.launch(kernel, size_.pixels());
}

std::vector<BufferSpec> KmCompositeStage::specs(const Blackboard& board) const {
  const std::size_t regions = board.get<std::uint32_t>("region_count");
  return {image_buffer(target_, size_, sizeof(float) * 4, View::Rgba),
          {"pencil-primaries", regions * 4 * sizeof(float) * 4},
          {"pencil-pigments", regions * 4 * sizeof(float) * 4}};
}

void KmCompositeStage::run(StageContext& context) {
  const auto& pairs = *context.board().get<std::shared_ptr<const std::vector<PencilPair>>>("pencil_pairs");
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
  upload(context, "pencil-primaries", primaries);
  upload(context, "pencil-pigments", pigments);
  auto kernel = context.kernel("colored_pencil.cl", "km_composite", options_.density_is_thickness ? "-DKM_THICKNESS" : "");
  kernel.set_args(context.buffer("lic-bottom"), context.buffer("lic-top"), context.buffer("paper"), context.buffer("labels"),
                  static_cast<int>(size_.pixels()), context.buffer("pencil-primaries"), context.buffer("pencil-pigments"),
                  options_.paper_texture, options_.grain, options_.thickness, context.buffer(target_));
  context.launch(kernel, size_.pixels());
}

}  // namespace pastel
