// Performance clients: each stage and each style at 512x512, 1024x678 and 1920x1080, with the peers measured
// in the same run: OpenCV ximgproc's GraphSegmentation for our segmentation, OpenCV's pencilSketch for the
// pencil styles.
// Times are device time per stage from the executor's OpenCL profiling (plus declared host work).
#include <benchmark/benchmark.h>

#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>
#include <opencv2/ximgproc/segmentation.hpp>

#include "apps/image_io.hpp"
#include "bench/raw_image.hpp"
#include "pipeline/styles.hpp"
#include "pipeline/stages/load_stage.hpp"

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

std::shared_ptr<const RawImage> sample(int width, int height) {
  return bench::raw_image(sample_bgr(width, height));
}

StyleOptions building() {
  StyleOptions options;
  options.region_strokes = {find_preset("building").stroke};
  return options;
}

// Runs a whole style with its default preset; reports the wall time of the run and every stage's time as a
// counter.
void BM_Style(benchmark::State& state, Style style) {
  const auto image = sample(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  auto options = building();
  if (style == Style::Charcoal) options.region_strokes = {find_preset("charcoal").stroke};
  if (style == Style::ColoredPencil) options.segment.k = 100;  // the tool's default for this style
  render(bench_runtime(), style, image, options);  // compile and cache the kernels outside the timing
  std::map<std::string, double> stage_ms;
  for (auto _ : state) {
    const auto rendering = render(bench_runtime(), style, image, options);
    state.SetIterationTime(rendering.report.wall_ms / 1000.0);
    for (const auto& stage : rendering.report.stages) stage_ms[stage.name] += stage.ms();
  }
  for (const auto& [name, ms] : stage_ms) {
    state.counters[name + "_ms"] = benchmark::Counter(ms, benchmark::Counter::kAvgIterations);
  }
  state.counters["megapixels"] = static_cast<double>(image->size.pixels()) / 1e6;
}

// Only the segmentation stages (after decoding and the Sobel gradient the region table needs), timed as the
// sum of their stage times.
void BM_Segmentation(benchmark::State& state) {
  const auto image = sample(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const auto run = [&] {
    Graph graph;
    graph.emplace<LoadStage>(image, std::array<float, 3>{1, 1, 1});
    graph.emplace<EtfStage>(image->size, EtfOptions{1.0f, 5, 0, 1.0f});
    add_segmentation(graph, image->size, SegmentOptions{});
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
  const auto search_ms = [&] {
    const auto report = render(bench_runtime(), Style::ColoredPencil, image, options).report;
    for (const auto& stage : report.stages) {
      if (stage.name == "color-search") return stage.ms();
    }
    return 0.0;
  };
  search_ms();
  for (auto _ : state) state.SetIterationTime(search_ms() / 1000.0);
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

// One iteration per repetition: bench/report.py asks for several repetitions and prints their median.
BENCHMARK_CAPTURE(BM_Style, pastel, Style::Pastel)->Apply(sizes)->Iterations(1);
BENCHMARK_CAPTURE(BM_Style, pencil, Style::Pencil)->Apply(sizes)->Iterations(1);
BENCHMARK_CAPTURE(BM_Style, pencil_classic, Style::PencilClassic)->Apply(sizes)->Iterations(1);
BENCHMARK_CAPTURE(BM_Style, charcoal, Style::Charcoal)->Apply(sizes)->Iterations(1);
BENCHMARK(BM_OpenCVPencilSketch)->Apply(sizes)->Iterations(1);
// The colored-pencil paper's picture size, and the common one.
void colored_sizes(benchmark::internal::Benchmark* bench) {
  bench->Args({640, 480})->Args({1024, 678})->UseManualTime()->Unit(benchmark::kMillisecond);
}
BENCHMARK_CAPTURE(BM_Style, colored_pencil, Style::ColoredPencil)->Apply(colored_sizes)->Iterations(1);
BENCHMARK(BM_ColorSearch)->Apply(colored_sizes)->Iterations(1);
BENCHMARK(BM_Segmentation)->Apply(sizes)->Iterations(1);
BENCHMARK(BM_OpenCVGraphSegmentation)->Apply(sizes)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
