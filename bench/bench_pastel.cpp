// Performance clients: each stage and each style at 512x512, 1024x678 and 1920x1080, with the peers measured
// in the same run: OpenCV ximgproc's GraphSegmentation for our segmentation, the exact thick filter for the
// fast one, OpenCV's pencilSketch and stylization for whole-image filters; every Table 1 preset end to end;
// and the device's own limits (streaming copy, multiply-add throughput) for the roofline.
// Times are device time per stage from the executor's OpenCL profiling (plus declared host work).
#include <benchmark/benchmark.h>

#include <algorithm>

#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>
#include <opencv2/ximgproc/segmentation.hpp>

#include "apps/image_io.hpp"
#include "bench/raw_image.hpp"
#include "pipeline/auto_regions.hpp"
#include "pipeline/stages/load_stage.hpp"
#include "pipeline/styles.hpp"

namespace {

using namespace pastel;

Runtime& bench_runtime() {
  static Runtime runtime(std::getenv("PASTEL_DEVICE") ? std::getenv("PASTEL_DEVICE") : "");
  return runtime;
}

// The bundled sample resized to the benchmark size (a photograph: real edges, texture and flat parts).
const cv::Mat& sample_bgr(int width, int height) {
  static std::map<std::pair<int, int>, cv::Mat> cache;
  auto& mat = cache[{width, height}];
  if (mat.empty()) {
    const cv::Mat source = cv::imread(std::string(PASTEL_EXAMPLES) + "/coffee.png", cv::IMREAD_COLOR);
    cv::resize(source, mat, cv::Size(width, height), 0, 0, cv::INTER_AREA);
  }
  return mat;
}

std::shared_ptr<const RawImage> sample(int width, int height) { return bench::raw_image(sample_bgr(width, height)); }

StyleOptions building() {
  StyleOptions options;
  options.region_strokes = {find_preset("building").stroke};
  return options;
}

// The options a style is timed with: the building preset (charcoal its own); for colored pencil the tool's k
// and its default contours.
StyleOptions style_options(Style style) {
  auto options = building();
  if (style == Style::Charcoal) options.region_strokes = {find_preset("charcoal").stroke};
  if (style == Style::ColoredPencil) {
    options.segment.k = 100;
    options.lines.strength = style_def(style).line_strength;
  }
  return options;
}

// Compiles (or loads) every program a style uses, on a small image, so the timed runs are warm.
void warm_up(Style style, const StyleOptions& options) { render(bench_runtime(), style, sample(96, 64), options); }

// Times whole renders of one style: the wall time of each run, and every stage's time (with its kernels' times
// "k.stage.kernel" and launches "n.stage.kernel") averaged over the runs as counters.
void time_renders(benchmark::State& state, Style style, const StyleOptions& options) {
  const auto image = sample(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  std::map<std::string, double> stage_ms;
  for (auto _ : state) {
    const auto rendering = render(bench_runtime(), style, image, options);
    state.SetIterationTime(rendering.report.wall_ms / 1000.0);
    for (const auto& stage : rendering.report.stages) {
      stage_ms[stage.name] += stage.ms();
      for (const auto& [kernel, ms] : stage.command_ms) stage_ms["k." + stage.name + "." + kernel] += ms;
      for (const auto& [kernel, count] : stage.command_count) stage_ms["n." + stage.name + "." + kernel] += count;
    }
  }
  for (const auto& [name, ms] : stage_ms) {
    state.counters[name + "_ms"] = benchmark::Counter(ms, benchmark::Counter::kAvgIterations);
  }
  state.counters["megapixels"] = static_cast<double>(image->size.pixels()) / 1e6;
}

// A whole style with its default preset.
void BM_Style(benchmark::State& state, Style style) {
  const auto options = style_options(style);
  warm_up(style, options);
  time_renders(state, style, options);
}

// A style as `pastel render` draws it by default: for pastel and charcoal strokes chosen per region (the
// analysis timed with the render), the detail pass, charcoal's lines; for the pencil styles their default
// preset. Counters: the analysis, the detail pass and the lines.
void BM_Default(benchmark::State& state, Style style) {
  const auto image = sample(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const bool strokes = style == Style::Pastel || style == Style::Charcoal;
  StyleOptions options;
  if (strokes) options.stroke_scale = automatic_stroke_scale(image->size);
  else apply_pencil_preset(default_pencil_preset(style), options);
  options.lines.strength = style_def(style).line_strength;
  const auto draw = [&](const std::shared_ptr<const RawImage>& photo, StyleOptions run) {
    const double analysis_ms = strokes ? use_automatic_strokes(bench_runtime(), photo, run).wall_ms : 0.0;
    return std::make_pair(analysis_ms, render(bench_runtime(), style, photo, run));
  };
  draw(sample(96, 64), options);
  double analysis_ms = 0.0, detail_ms = 0.0, lines_ms = 0.0;
  for (auto _ : state) {
    const auto [analysis, rendering] = draw(image, options);
    state.SetIterationTime((analysis + rendering.report.wall_ms) / 1000.0);
    analysis_ms += analysis;
    for (const auto& stage : rendering.report.stages) {
      if (stage.name.rfind("detail", 0) == 0) detail_ms += stage.ms();
      if (stage.name.rfind("lines", 0) == 0) lines_ms += stage.ms();
    }
  }
  state.counters["analysis_ms"] = benchmark::Counter(analysis_ms, benchmark::Counter::kAvgIterations);
  state.counters["detail_ms"] = benchmark::Counter(detail_ms, benchmark::Counter::kAvgIterations);
  state.counters["lines_ms"] = benchmark::Counter(lines_ms, benchmark::Counter::kAvgIterations);
}

// Time and peak device memory of one style from 256x256 to 4096x4096, one timed run per size. PoCL compiles
// a work-group function for each work-group size it picks, which depends on the image size, so every size
// is first rendered once untimed (without that, 256x256 measured its compilation: 4x the time of 512x512).
void BM_Scaling(benchmark::State& state, Style style) {
  const auto image = sample(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const auto options = style_options(style);
  render(bench_runtime(), style, image, options);
  std::size_t peak = 0;
  for (auto _ : state) {
    const auto report = render(bench_runtime(), style, image, options).report;
    state.SetIterationTime(report.wall_ms / 1000.0);
    peak = std::max(peak, report.peak_device_bytes);
  }
  state.counters["peak_MiB"] = static_cast<double>(peak) / 1048576.0;
  state.counters["megapixels"] = static_cast<double>(image->size.pixels()) / 1e6;
}

// The pastel style with one Table 1 preset (fast filter), whole: the "every preset under 1 s" target.
void BM_Preset(benchmark::State& state, const std::string& preset) {
  StyleOptions options;
  options.region_strokes = {find_preset(preset).stroke};
  warm_up(Style::Pastel, options);
  time_renders(state, Style::Pastel, options);
}

// The thick filter stage alone (inside a pastel render), exact or fast, for one preset.
void BM_ThickFilter(benchmark::State& state, const std::string& preset, FilterMethod method) {
  const auto image = sample(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  StyleOptions options;
  options.region_strokes = {find_preset(preset).stroke};
  options.filter.method = method;
  warm_up(Style::Pastel, options);
  for (auto _ : state) {
    double ms = 0;
    for (const auto& stage : render(bench_runtime(), Style::Pastel, image, options).report.stages) {
      if (stage.name == "thick-filter") ms = stage.ms();
    }
    state.SetIterationTime(ms / 1000.0);
  }
}

// OpenCV's edge-preserving stylization with its documented defaults (σs 60, σr 0.45).
void BM_OpenCVStylization(benchmark::State& state) {
  const cv::Mat& bgr = sample_bgr(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  cv::Mat out;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    cv::stylization(bgr, out, 60.0f, 0.45f);
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
}

// Device time of one launch of a kernel from limits.cl.
double launch_ms(compute::kernel& kernel, std::size_t items) {
  auto event = bench_runtime().queue().enqueue_1d_range_kernel(kernel, 0, items, 0);
  event.wait();
  return static_cast<double>(event.duration<std::chrono::nanoseconds>().count()) / 1e6;
}

// Streaming bandwidth: a float4 copy of 512 MiB (past any cache), bytes read plus written.
void BM_DeviceCopy(benchmark::State& state) {
  const int count = 32 << 20;
  const std::size_t bytes = sizeof(float) * 4 * static_cast<std::size_t>(count);
  compute::buffer source(bench_runtime().context(), bytes), target(bench_runtime().context(), bytes);
  const float zero = 0.0f;
  bench_runtime().queue().enqueue_fill_buffer(source, &zero, sizeof(zero), 0, bytes).wait();
  auto kernel = bench_runtime().programs().kernel("limits.cl", "stream_copy");
  kernel.set_args(source, target, count);
  launch_ms(kernel, static_cast<std::size_t>(count));
  for (auto _ : state) state.SetIterationTime(launch_ms(kernel, static_cast<std::size_t>(count)) / 1000.0);
  state.counters["GBps"] = benchmark::Counter(
      2.0 * static_cast<double>(bytes) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// Arithmetic throughput: 64 flops a round, 4096 rounds, on 65 536 work-items.
void BM_DeviceMultiplyAdd(benchmark::State& state) {
  const int items = 1 << 16, rounds = 4096;
  compute::buffer out(bench_runtime().context(), sizeof(float) * items);
  auto kernel = bench_runtime().programs().kernel("limits.cl", "multiply_add_chains");
  kernel.set_args(rounds, 0.999f, 0.001f, out);
  launch_ms(kernel, items);
  for (auto _ : state) state.SetIterationTime(launch_ms(kernel, items) / 1000.0);
  state.counters["GFLOPs"] = benchmark::Counter(64.0 * rounds * items * static_cast<double>(state.iterations()) / 1e9,
                                                benchmark::Counter::kIsRate);
}

// Only the segmentation stages (after decoding and the Sobel gradient the region table needs), timed as the
// sum of their stage times.
void BM_Segmentation(benchmark::State& state) {
  const auto image = sample(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const auto run = [&] {
    Graph graph;
    graph.emplace<LoadStage>(image, std::array<float, 3>{1, 1, 1});
    graph.emplace<EtfStage>(image->size, EtfOptions{1.0f, 5, 0, 1.0f});
    add_segmentation(graph, image->size, SegmentOptions{}, [] {});
    Executor executor(bench_runtime());
    double ms = 0;
    for (const auto& stage : executor.run(graph).stages) {
      if (stage.name.rfind("segment-", 0) == 0) ms += stage.ms();
    }
    return ms;
  };
  run();
  for (auto _ : state) state.SetIterationTime(run() / 1000.0);
}

void BM_OpenCVGraphSegmentation(benchmark::State& state) {
  const cv::Mat& bgr = sample_bgr(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  auto segmentation = cv::ximgproc::segmentation::createGraphSegmentation(0.8, 500, 50);
  cv::Mat labels;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    segmentation->processImage(bgr, labels);
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
}

// The colored-pencil search alone: every ordered pair of the 24-pencil set at two transparencies, per region
// of the colour-homogeneous segmentation (k 100), timed as the color-search stage.
void BM_ColorSearch(benchmark::State& state) {
  const auto image = sample(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  StyleOptions options;
  options.segment.k = 100;
  std::uint64_t candidates = 0;
  double scoring_ms = 0.0;
  const auto search_ms = [&] {
    Executor executor(bench_runtime());
    const auto report = render(Placement(bench_runtime()), Style::ColoredPencil, image, options, &executor).report;
    candidates = executor.board().get(board::kSearchCandidates);
    for (const auto& stage : report.stages) {
      if (stage.name != "color-search") continue;
      scoring_ms = stage.command_ms.count("pair_errors") ? stage.command_ms.at("pair_errors") : 0.0;
      return stage.ms();
    }
    return 0.0;
  };
  search_ms();
  for (auto _ : state) state.SetIterationTime(search_ms() / 1000.0);
  // The device's share of the search against the candidates it scored, for the roofline.
  state.counters["candidates"] = static_cast<double>(candidates);
  state.counters["pair_errors_ms"] = scoring_ms;
}

// OpenCV's pencil filter with the parameters a user would take from its documentation.
void BM_OpenCVPencilSketch(benchmark::State& state) {
  const cv::Mat& bgr = sample_bgr(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  cv::Mat gray, colour;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    cv::pencilSketch(bgr, gray, colour, 60.0f, 0.07f, 0.05f);
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
}

void sizes(benchmark::internal::Benchmark* bench) {
  bench->Args({512, 512})->Args({1024, 678})->Args({1920, 1080})->UseManualTime()->Unit(benchmark::kMillisecond);
}

// The colored-pencil paper's picture size, and the common one.
void colored_sizes(benchmark::internal::Benchmark* bench) {
  bench->Args({640, 480})->Args({1024, 678})->UseManualTime()->Unit(benchmark::kMillisecond);
}

// Every style of the registry; one iteration per repetition (bench/report.py asks for several repetitions
// and prints their median). A style with the per-region pencil search runs at its paper's size and the
// common one, and its default is its style run.
const bool styles_registered = [] {
  for (const auto& def : style_registry()) {
    std::string name = def.name;
    std::replace(name.begin(), name.end(), '-', '_');
    const bool search = def.reads_part(OptionPart::PencilSearch);
    benchmark::RegisterBenchmark(("BM_Style/" + name).c_str(), BM_Style, def.style)
        ->Apply(search ? colored_sizes : sizes)
        ->Iterations(1);
    if (!search) benchmark::RegisterBenchmark(("BM_Default/" + name).c_str(), BM_Default, def.style)->Apply(sizes)->Iterations(1);
  }
  return true;
}();
BENCHMARK(BM_OpenCVPencilSketch)->Apply(sizes)->Iterations(1);
BENCHMARK(BM_ColorSearch)->Apply(colored_sizes)->Iterations(1);
BENCHMARK(BM_Segmentation)->Apply(sizes)->Iterations(1);
BENCHMARK(BM_OpenCVGraphSegmentation)->Apply(sizes)->Iterations(1);
BENCHMARK(BM_OpenCVStylization)->Apply(sizes)->Iterations(1);

// Every Table 1 preset (and charcoal) end to end at 1024x678.
const bool presets_registered = [] {
  for (const auto& preset : presets()) {
    benchmark::RegisterBenchmark(("BM_Preset/" + preset.name).c_str(), BM_Preset, preset.name)
        ->Args({1024, 678})
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  }
  // The fast filter at every size for the representative rows; the exact one where it takes seconds, not minutes.
  for (const std::string preset : {"building", "sky", "skin", "all-smearing"}) {
    benchmark::RegisterBenchmark(("BM_ThickFilter/fast/" + preset).c_str(), BM_ThickFilter, preset, FilterMethod::Fast)
        ->Apply(sizes)
        ->Iterations(1);
    benchmark::RegisterBenchmark(("BM_ThickFilter/exact/" + preset).c_str(), BM_ThickFilter, preset,
                                 FilterMethod::Exact)
        ->Args({512, 512})
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1)
        ->Repetitions(3);
  }
  benchmark::RegisterBenchmark("BM_ThickFilter/exact/building", BM_ThickFilter, "building", FilterMethod::Exact)
      ->Args({1024, 678})
      ->Args({1920, 1080})
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond)
      ->Iterations(1)
      ->Repetitions(3);
  return true;
}();
void scaling_sizes(benchmark::internal::Benchmark* bench) {
  bench->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(1);
  for (const int side : {256, 512, 1024, 2048, 4096}) bench->Args({side, side});
}
BENCHMARK_CAPTURE(BM_Scaling, pastel, Style::Pastel)->Apply(scaling_sizes);
BENCHMARK_CAPTURE(BM_Scaling, pencil, Style::Pencil)->Apply(scaling_sizes);
BENCHMARK_CAPTURE(BM_Scaling, pencil_classic, Style::PencilClassic)->Apply(scaling_sizes);
BENCHMARK_CAPTURE(BM_Scaling, charcoal, Style::Charcoal)->Apply(scaling_sizes);
BENCHMARK_CAPTURE(BM_Scaling, colored_pencil, Style::ColoredPencil)->Apply(scaling_sizes);
BENCHMARK(BM_DeviceCopy)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_DeviceMultiplyAdd)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
