// Stages on several devices: the default placement, and the same picture under any placement.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "host/memory_budget.hpp"
#include "pipeline/auto_regions.hpp"
#include "pipeline/styles.hpp"
#include "tests/support.hpp"

namespace pastel::test {
namespace {

// A second device beside the tests' own: another listed device when there is one (PoCL's basic beside
// pthread on CI), else the same device through a context of its own. Either way every edge between the two
// is a transfer through host memory.
Runtime& second_runtime() {
  static std::unique_ptr<Runtime> second;
  if (!second) {
    compute::device other = runtime().device();
    for (const auto& entry : list_devices()) {
      if (entry.device.id() != runtime().device().id()) {
        other = entry.device;
        break;
      }
    }
    second = std::make_unique<Runtime>(other);
    std::printf("second device: %s%s\n", other.name().c_str(),
                other.id() == runtime().device().id() ? " (the first, in another context)" : "");
  }
  return *second;
}

std::shared_ptr<RawImage> shapes_photo(Fresh& fresh, ImageSize size) {
  const double cx = fresh.uniform(0.3f, 0.7f) * size.width, cy = fresh.uniform(0.3f, 0.7f) * size.height;
  const double noise_seed = fresh.uniform(0.0f, 100.0f);
  return painted_photo(size, [&](int x, int y) -> std::array<double, 3> {
    const bool disc = std::hypot(x - cx, y - cy) < size.height / 3.0;
    const bool bar = y > size.height * 3 / 4;
    const double ripple = 0.04 * std::sin(0.7 * x + 0.3 * y + noise_seed);
    return {disc ? 0.2 : 0.6 + ripple, bar ? 0.3 : 0.5 - 0.3 * x / size.width + ripple, disc ? 0.8 : 0.3 + ripple};
  });
}

std::vector<std::string> stage_names(Style style, std::shared_ptr<const RawImage> image, const StyleOptions& options) {
  Graph graph;
  build_graph(graph, style, std::move(image), options);
  std::vector<std::string> names;
  for (const auto& stage : graph.stages()) names.push_back(stage->name());
  return names;
}

struct Placed {
  FloatImage picture;
  std::size_t transfers = 0;
  std::set<std::size_t> devices_used;
  std::map<std::string, std::size_t> stage_devices;
};

Placed render_placed(const Placement& placement, Style style, std::shared_ptr<const RawImage> image, StyleOptions options) {
  if (style == Style::Pastel) use_automatic_strokes(placement, image, options);
  Executor executor(placement);
  auto rendering = render(placement, style, image, options, &executor);
  Placed placed;
  placed.picture = std::move(rendering.picture);
  for (const auto& timing : rendering.report.transfers) placed.transfers += timing.command_count.size();
  for (const auto& stage : rendering.report.stages) {
    placed.devices_used.insert(stage.device);
    placed.stage_devices[stage.name] = stage.device;
  }
  return placed;
}

TEST(Placement, PutsPerPixelStagesOnTheFastestDeviceAndHostStagesBesideTheHost) {
  Runtime& first = runtime();
  Runtime& second = second_runtime();
  Placement placement({&first, &second});
  // Equal devices: the first listed is the fastest, the other CPU device takes the host stages.
  const bool equal = first.device().compute_units() == second.device().compute_units() &&
                     first.device().clock_frequency() == second.device().clock_frequency();
  if (equal) {
    EXPECT_EQ(placement.fastest(), 0u);
  }
  EXPECT_NE(placement.beside_host(), placement.fastest());
  Fresh fresh;
  const auto image = shapes_photo(fresh, {64, 48});
  Graph graph;
  build_graph(graph, Style::Pastel, image, StyleOptions{});
  for (const auto& stage : graph.stages()) {
    const bool host = stage->affinity() == Affinity::Host;
    EXPECT_EQ(placement.device_for(*stage), host ? placement.beside_host() : placement.fastest()) << stage->name();
  }
  placement.place("etf", placement.beside_host());
  for (const auto& stage : graph.stages()) {
    if (stage->name() == "etf") {
      EXPECT_EQ(placement.device_for(*stage), placement.beside_host());
    }
  }
  // A lone device takes everything.
  Placement alone(second);
  for (const auto& stage : graph.stages()) EXPECT_EQ(alone.device_for(*stage), 0u);
}

// Every style, on one device and under several placements over two: the same picture, bit for bit (the two
// are PoCL CPU devices, whose kernels round alike).
TEST(Placement, EveryStyleDrawsTheSamePictureUnderEveryPlacement) {
  Fresh fresh;
  const auto image = shapes_photo(fresh, {80, 56});
  StyleOptions options;
  options.seed = fresh.seed();
  options.region_strokes[0].along = 8;  // keep the test fast
  options.lines.strength = 0.4f;
  Runtime& first = runtime();
  Runtime& second = second_runtime();
  for (const auto& def : style_registry()) {
    const Style style = def.style;
    SCOPED_TRACE(style_name(style));
    const auto alone = render_placed(first, style, image, options);
    EXPECT_EQ(alone.transfers, 0u);

    Placement by_default({&first, &second});
    Placement reversed({&second, &first});
    // Stage by stage, alternately: every edge crosses between the devices.
    Placement alternating({&first, &second});
    const auto names = stage_names(style, image, options);
    for (std::size_t i = 0; i < names.size(); ++i) alternating.place(names[i], i % 2);
    if (style == Style::Pastel) alternating.place("auto-param-labels", 1);
    const auto all_on_second = render_placed(second, style, image, options);
    for (const auto* placement : {&by_default, &reversed, &alternating}) {
      const auto placed = render_placed(*placement, style, image, options);
      EXPECT_GT(placed.transfers, 0u);
      EXPECT_EQ(placed.devices_used.size(), 2u);
      ASSERT_EQ(placed.picture.data.size(), alone.picture.data.size());
      EXPECT_EQ(placed.picture.data, alone.picture.data);
    }
    EXPECT_EQ(all_on_second.picture.data, alone.picture.data);
  }
}

// Each layer filtered by a stage of its own, alternate layers on the two devices at once: the picture of the
// layers filtered together on one device, with the fast filter (over one band, and over several) and the
// exact one.
TEST(Placement, LayersFilteredApartOnTwoDevicesDrawTheSamePicture) {
  Fresh fresh;
  const auto image = shapes_photo(fresh, {72, 52});
  Runtime& first = runtime();
  Runtime& second = second_runtime();
  for (int variant = 0; variant < 3; ++variant) {
    SCOPED_TRACE(variant);
    StyleOptions options;
    options.seed = fresh.seed();
    options.layers = fresh.integer(2, 4);
    if (variant == 1) options.filter.band_bytes = std::size_t{64} << 10;
    if (variant == 2) options.filter.method = FilterMethod::Exact;
    const auto together = render_placed(first, Style::Pastel, image, options);
    options.filter_layers_apart = true;
    Placement apart({&first, &second});
    for (int layer = 0; layer < options.layers; ++layer)
      apart.place("thick-filter-" + std::to_string(layer), layer % 2);
    const auto placed = render_placed(apart, Style::Pastel, image, options);
    for (int layer = 0; layer < options.layers; ++layer) {
      EXPECT_EQ(placed.stage_devices.at("thick-filter-" + std::to_string(layer)), static_cast<std::size_t>(layer % 2));
    }
    EXPECT_EQ(placed.stage_devices.count("thick-filter"), 0u);
    ASSERT_EQ(placed.picture.data.size(), together.picture.data.size());
    EXPECT_EQ(placed.picture.data, together.picture.data);
  }
}

// Stages that only wait on the host for what an earlier stage read back (union-find's sorted edges) take
// no copy of those buffers, wherever they run.
TEST(Placement, CopiesOnlyWhatAStageReadsOnItsDevice) {
  Fresh fresh;
  const auto image = shapes_photo(fresh, {64, 48});
  StyleOptions options;
  options.seed = fresh.seed();
  Placement placement({&runtime(), &second_runtime()});
  Executor executor(placement);
  const auto report = render(placement, Style::Pencil, image, options, &executor).report;
  std::set<std::string> copied;
  for (const auto& timing : report.transfers)
    for (const auto& [buffer, ms] : timing.command_ms) copied.insert(buffer);
  EXPECT_FALSE(copied.count("sorted-keys"));
  EXPECT_FALSE(copied.count("sorted-ids"));
  // The region statistics beside the host read the photo and the gradient made on the fastest device.
  EXPECT_TRUE(copied.count("rgb"));
  EXPECT_TRUE(copied.count("gradient"));
  // Every device command of every stage is on the timeline once, on its stage's device lane, and every
  // stage with host work has it on the host lane.
  std::map<std::pair<std::string, int>, int> spans;
  for (const auto& span : report.timeline) {
    ++spans[{span.stage, span.lane}];
    EXPECT_LE(span.start_us, span.end_us) << span.stage << " " << span.command;
  }
  for (const auto& stage : report.stages) {
    int commands = 0;
    for (const auto& [command, count] : stage.command_count) commands += count;
    EXPECT_EQ((spans[{stage.name, static_cast<int>(stage.device)}]), commands) << stage.name;
    if (stage.host_ms > 0.0) {
      EXPECT_GT((spans[{stage.name, TimelineSpan::kHost}]), 0) << stage.name;
    }
  }
  std::set<int> lanes;
  for (const auto& [key, count] : spans) lanes.insert(key.second);
  EXPECT_TRUE(lanes.count(TimelineSpan::kHost));
  EXPECT_TRUE(lanes.count(0) && lanes.count(1));
}

TEST(Placement, CpuDevicesOfOneRunShareTheHostsMemory) {
  const auto device = runtime().device();
  Runtime alone(device), first(device), second(device);
  share_host_memory({&alone});
  share_host_memory({&first, &second});
  const bool cpu = (device.type() & CL_DEVICE_TYPE_CPU) != 0;
  if (!cpu) {
    EXPECT_EQ(first.memory_limit(), alone.memory_limit()) << "a GPU has memory of its own";
    return;
  }
  // Each takes half of what one alone would (the memory available moves a little between the readings).
  const auto half = static_cast<double>(alone.memory_limit()) / 2.0;
  EXPECT_NEAR(static_cast<double>(first.memory_limit()), half, 0.05 * half);
  EXPECT_EQ(first.memory_limit(), second.memory_limit());
  EXPECT_LE(first.memory_limit() + second.memory_limit(), available_memory() / 4 * 3 + (alone.memory_limit() / 20));
}

}  // namespace
}  // namespace pastel::test
