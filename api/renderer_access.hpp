#pragma once
// The command line's way into pastel::Renderer (not installed): `pastel render` draws through the same
// Renderer, and the same code path, as a program using the public interface. What it needs beyond that
// interface is here: settings it parsed from its own flags, a photo it decoded itself, the picture before it
// is rounded to a sample type (the output file's extension picks 8 or 16 bits), the region map and every
// stage's buffers for its extra outputs, and two hooks in the middle of the render.
#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "api/render_settings.hpp"
#include "pastel/pastel.hpp"
#include "pipeline/graph.hpp"
#include "pipeline/styles.hpp"

namespace pastel {

struct RenderHooks {
  // Called once the programs the render builds on `runtime` are known, before it builds any; what it returns
  // is kept until the render ends (the tool starts a process that compiles them on another core).
  std::function<std::shared_ptr<void>(Runtime& runtime, const std::vector<ProgramKey>& programs)> before_building;
  // Called with how long the render will take and the settings it renders with, before it starts (the tool
  // announces long renders, naming the flags that made them long).
  std::function<void(const RenderEstimate& estimate, const RenderSettings& settings)> before_rendering;
  bool keep_stages = false;  // keep every stage's buffers after the render, for dump_stages
};

struct ToolRendering {
  Rendering rendering;                       // the picture in [0, 1], each pixel's stroke row, the stage times
  std::vector<StrokeParams> region_strokes;  // the stroke table rendering.param_labels index
  std::shared_ptr<Executor> executor;        // with keep_stages: the buffers of every stage
};

struct RendererAccess {
  // One renderer per device of options.device, with the same placement-free options each; their CPU devices
  // share the host's memory (a batch renders on all of them at once).
  static std::vector<Renderer> one_per_device(const RendererOptions& options);

  // `settings` checked against the renderer's devices, before any photo is read.
  static ResolvedSettings resolve(const Renderer& renderer, RenderSettings& settings);
  // Throws InvalidArgument where a photo of `width` x `height` needs more device or host memory for `style`
  // than the renderer may use; `pixel_limit` is the most pixels that pass, for a decoder to stop at.
  static void check_size(const Renderer& renderer, Style style, int width, int height);
  static std::size_t pixel_limit(const Renderer& renderer, Style style);

  // The renderer's devices, caches and last profile; pastel::Error for a renderer moved from.
  static Renderer::State& state(const Renderer& renderer);

  // What Renderer::render draws, from settings as parsed; last_profile() then returns its profile.
  static ToolRendering render(Renderer& renderer, std::shared_ptr<const RawImage> photo, RenderSettings settings,
                              const RenderHooks& hooks = {});
};

}  // namespace pastel
