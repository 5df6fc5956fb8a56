#pragma once
// What every test shares: one OpenCL runtime (device, context, queue, program cache) for the whole run,
// a stage that hands host data to a graph, and fresh random inputs whose seed is printed on failure.
#include <gtest/gtest.h>

#include <any>
#include <array>
#include <memory>
#include <cstring>
#include <functional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "host/device.hpp"
#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"

namespace pastel::test {

// The device named by PASTEL_TEST_DEVICE, else the default choice (PoCL's CPU device on CI).
Runtime& runtime();

// A fresh generator per test; the seed goes into the failure message so a failure can be replayed
// (PASTEL_TEST_SEED pins it).
class Fresh {
 public:
  Fresh();
  std::mt19937& engine() { return engine_; }
  float uniform(float lo = 0.0f, float hi = 1.0f) { return std::uniform_real_distribution<float>(lo, hi)(engine_); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(engine_); }
  std::vector<float> floats(std::size_t n, float lo = 0.0f, float hi = 1.0f);
  std::uint32_t seed() const { return seed_; }

 private:
  std::uint32_t seed_;
  std::mt19937 engine_;
  ::testing::ScopedTrace trace_;
};

// Outputs host vectors under buffer names (and values on the blackboard) so one stage can be run alone.
class HostBuffers : public Stage {
 public:
  HostBuffers() : Stage("host-buffers", {}, {}) {}
  template <class T>
  HostBuffers& add(const std::string& name, const std::vector<T>& values) {
    std::vector<unsigned char> bytes(values.size() * sizeof(T));
    if (!bytes.empty()) std::memcpy(bytes.data(), values.data(), bytes.size());
    buffers_.push_back({name, std::move(bytes)});
    add_output(name);
    return *this;
  }
  template <class T>
  HostBuffers& put(const BoardKey<T>& key, T value) {
    writes(key);
    board_values_.push_back([key, value](StageContext& context) { context.put(key, value); });
    return *this;
  }
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  void run(StageContext& context) override;

 private:
  struct Entry {
    std::string name;
    std::vector<unsigned char> bytes;
  };
  std::vector<Entry> buffers_;
  std::vector<std::function<void(StageContext&)>> board_values_;
};

template <class T>
std::vector<T> read(Executor& executor, const std::string& name) {
  return executor.read<T>(name, executor.spec(name).bytes / sizeof(T));
}

// Runs `graph` keeping every buffer.
Executor run_all(Graph& graph);

// Programs as "FILE OPTIONS" lines, a set (the order the stages ask in is not the point), readable in a failure.
std::set<std::string> program_names(const std::vector<ProgramKey>& programs);

// An 8-bit BGR photo whose pixel (x, y) is `bgr(x, y)`, each channel in [0, 1].
std::shared_ptr<RawImage> painted_photo(ImageSize size, const std::function<std::array<double, 3>(int, int)>& bgr);

// The bundled sample photo (examples/coffee.png) resized to `width`, 8-bit, as load_image decodes it.
RawImage sample_photo(int width);

// `png` with a chunk of `type` and `data` inserted after IHDR, its CRC computed.
std::vector<unsigned char> with_png_chunk(std::vector<unsigned char> png, const char* type,
                                          const std::vector<unsigned char>& data);

}  // namespace pastel::test
