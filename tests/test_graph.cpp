// The stage graph: ordering, validation, buffer reuse by lifetime, per-stage timing.
#include <algorithm>

#include "host/error.hpp"
#include "pipeline/buffer_keys.hpp"
#include "pipeline/stages/directions_stage.hpp"
#include "pipeline/stages/pencil_stage.hpp"
#include "tests/support.hpp"

namespace pastel::test {
namespace {

// Adds 1 to every float of `in`, writing `out` (on the host: the graph, not a kernel, is under test).
class AddOne : public Stage {
 public:
  AddOne(std::string in, std::string out, std::size_t n)
      : Stage("add-one-" + out, {in}, {out}), in_(std::move(in)), out_(std::move(out)), n_(n) {}
  std::vector<BufferSpec> specs(const Blackboard&) const override { return {{out_, n_ * sizeof(float)}}; }
  void run(StageContext& context) override {
    std::vector<float> values(n_);
    context.read(context.buffer(in_), 0, n_ * sizeof(float), values.data());
    for (auto& v : values) v += 1.0f;
    context.write(context.buffer(out_), 0, n_ * sizeof(float), values.data());
  }

 private:
  std::string in_, out_;
  std::size_t n_;
};

// A stage that takes buffers of the graph's choosing takes keys, and refuses one of another layout.
TEST(Graph, StagesRefuseBufferKeysOfAnotherLayout) {
  const ImageSize size{8, 8};
  EXPECT_NO_THROW(LicStage(size, LicOptions{}, buffers::kNoiseTop, buffers::kDirectionTop, buffers::kLicTop));
  EXPECT_THROW(LicStage(size, LicOptions{}, buffers::kRgb), std::logic_error);
  EXPECT_THROW(LicStage(size, LicOptions{}, buffers::kPencilNoise, buffers::kLuma), std::logic_error);
  EXPECT_THROW(DirectionsStage(size, DirectionRule::Classic, buffers::kEtf, 0.0f, 1, buffers::kLabels),
               std::logic_error);
  EXPECT_EQ(buffers::kLabels.spec(size).bytes, size.pixels() * 4);
  EXPECT_EQ(buffers::kNoise.spec(size, 3).bytes, size.pixels() * 16 * 3);
}

// A LIC without sharp boundaries reads no labels, so it does not wait for the segmentation: the flow lines'
// LIC runs on the device while the host merges the regions.
TEST(Graph, ALicWaitsForTheLabelsOnlyWithSharpBoundaries) {
  const ImageSize size{8, 8};
  const auto reads_labels = [](const Stage& stage) {
    const auto& inputs = stage.inputs();
    return std::find(inputs.begin(), inputs.end(), std::string(buffers::kLabels)) != inputs.end();
  };
  EXPECT_FALSE(reads_labels(
      LicStage(size, LicOptions{10, 1.0f, false}, buffers::kLinesAcross, buffers::kEtf, buffers::kLinesAlong)));
  EXPECT_TRUE(reads_labels(LicStage(size, LicOptions{10, 1.0f, true})));
}

TEST(Graph, RunsStagesInDependencyOrderWhateverTheInsertionOrder) {
  Graph graph;
  const std::size_t n = 1000;
  graph.emplace<AddOne>("b", "c", n);
  graph.emplace<AddOne>("a", "b", n);
  graph.emplace<HostBuffers>().add("a", std::vector<float>(n, 1.0f));
  graph.keep("c");
  Executor executor(runtime());
  const auto report = executor.run(graph);
  ASSERT_EQ(report.stages.size(), 3u);
  EXPECT_EQ(report.stages[0].name, "host-buffers");
  EXPECT_EQ(report.stages[1].name, "add-one-b");
  EXPECT_EQ(report.stages[2].name, "add-one-c");
  const auto c = read<float>(executor, "c");
  for (float v : c) ASSERT_EQ(v, 3.0f);
  for (const auto& stage : report.stages) EXPECT_GE(stage.device_ms, 0.0);
}

TEST(Graph, ReusesBuffersWhoseLastReaderHasRun) {
  Graph graph;
  const std::size_t n = 1 << 16;
  graph.emplace<HostBuffers>().add("s0", std::vector<float>(n, 0.0f));
  for (int i = 0; i < 6; ++i) graph.emplace<AddOne>("s" + std::to_string(i), "s" + std::to_string(i + 1), n);
  graph.keep("s6");
  Executor executor(runtime());
  const auto report = executor.run(graph);
  // A chain only ever needs its current input and output alive: two or three buffers, not seven.
  EXPECT_LE(report.peak_device_bytes, 3 * n * sizeof(float));
  EXPECT_EQ(read<float>(executor, "s6")[0], 6.0f);
}

// Reads `in` slowly into `out`: each item spins through a dependent chain first.
class SlowCopy : public Stage {
 public:
  SlowCopy(std::string in, std::string out, std::size_t n, int spin)
      : Stage("slow-copy", {in}, {out}), in_(std::move(in)), out_(std::move(out)), n_(n), spin_(spin) {}
  std::vector<BufferSpec> specs(const Blackboard&) const override { return {{out_, n_ * sizeof(float)}}; }
  void run(StageContext& context) override {
    auto kernel = context.kernel("limits.cl", "slow_copy");
    kernel.set_args(context.buffer(in_), context.buffer(out_), static_cast<int>(n_), spin_);
    context.launch(kernel, n_);
  }

 private:
  std::string in_, out_;
  std::size_t n_;
  int spin_;
};

// Writes `value` over all of `out` as soon as it may.
class Fill : public Stage {
 public:
  Fill(std::string out, std::size_t n, float value) : Stage("fill-" + out, {}, {out}), out_(std::move(out)), n_(n), value_(value) {}
  std::vector<BufferSpec> specs(const Blackboard&) const override { return {{out_, n_ * sizeof(float)}}; }
  void run(StageContext& context) override { context.fill(context.buffer(out_), &value_, sizeof(value_), 0, n_ * sizeof(float)); }

 private:
  std::string out_;
  std::size_t n_;
  float value_;
};

// A buffer goes back to the pool when its last reader is enqueued, not when it has run: the next stage to
// take it must wait for that reader. On a queue free to reorder, a fill of the recycled buffer would
// otherwise land while the slow reader still reads it.
TEST(Graph, ARecycledBufferIsNotWrittenWhileItsLastReaderRuns) {
  Runtime any_order(runtime().device(), QueueOrder::OutOfOrder);
  const std::size_t n = 4096;
  for (int trial = 0; trial < 3; ++trial) {
    Graph graph;
    graph.emplace<HostBuffers>().add("source", std::vector<float>(n, 1.0f));
    graph.emplace<SlowCopy>("source", "copy", n, 100000);
    graph.emplace<Fill>("recycled", n, 7.0f);
    graph.keep("copy");
    graph.keep("recycled");
    Executor executor(any_order);
    executor.run(graph);
    EXPECT_EQ(executor.spec("recycled").bytes, n * sizeof(float));
    const auto copy = executor.read<float>("copy", n);
    for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(copy[i], 1.0f) << "item " << i << " trial " << trial;
    const auto recycled = executor.read<float>("recycled", n);
    for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(recycled[i], 7.0f) << "item " << i;
  }
}

// Counts its input's floats onto the blackboard, or reads that count back into `out` (with `declare` false,
// without declaring the entry).
class CountOnBoard : public Stage {
 public:
  enum class Role { Put, Get };
  CountOnBoard(Role role, std::string buffer, bool declare = true)
      : Stage(role == Role::Put ? "count-put" : "count-get", role == Role::Put ? std::vector<std::string>{buffer} : std::vector<std::string>{},
              role == Role::Get ? std::vector<std::string>{buffer} : std::vector<std::string>{}),
        role_(role),
        buffer_(std::move(buffer)) {
    if (!declare) return;
    if (role == Role::Put) writes(board::kDartCount);
    if (role == Role::Get) reads(board::kDartCount);
  }
  std::vector<BufferSpec> specs(const Blackboard& board) const override {
    if (role_ == Role::Put) return {};
    return {{buffer_, board.get(board::kDartCount) * sizeof(float)}};
  }
  void run(StageContext& context) override {
    if (role_ == Role::Put) {
      context.put(board::kDartCount, static_cast<std::uint32_t>(context.buffer(buffer_).size() / sizeof(float)));
    } else {
      const std::vector<float> ones(context.get(board::kDartCount), 1.0f);
      context.write(context.buffer(buffer_), 0, ones.size() * sizeof(float), ones.data());
    }
  }

 private:
  Role role_;
  std::string buffer_;
};

TEST(Graph, OrdersStagesByTheBlackboardEntriesTheyDeclareAndRefusesUndeclaredOnes) {
  Fresh fresh;
  const auto n = static_cast<std::size_t>(fresh.integer(1, 5000));
  {
    // The reader is added first; only the blackboard edge puts it after the writer.
    Graph graph;
    graph.emplace<CountOnBoard>(CountOnBoard::Role::Get, "copy");
    graph.emplace<CountOnBoard>(CountOnBoard::Role::Put, "source");
    graph.emplace<HostBuffers>().add("source", std::vector<float>(n, 2.0f));
    graph.keep("copy");
    Executor executor(runtime());
    const auto report = executor.run(graph);
    EXPECT_EQ(report.stages.back().name, "count-get");
    EXPECT_EQ(read<float>(executor, "copy"), std::vector<float>(n, 1.0f));
  }
  {
    Graph graph;
    graph.emplace<CountOnBoard>(CountOnBoard::Role::Get, "copy");
    Executor executor(runtime());
    EXPECT_THROW(executor.run(graph), std::logic_error);  // no stage writes the entry
  }
  {
    Graph graph;
    graph.emplace<HostBuffers>().add("source", std::vector<float>(n, 2.0f));
    graph.emplace<CountOnBoard>(CountOnBoard::Role::Put, "source", false);
    Executor executor(runtime());
    EXPECT_THROW(executor.run(graph), std::logic_error);  // put without declaring it
  }
  {
    Graph graph;
    graph.emplace<CountOnBoard>(CountOnBoard::Role::Put, "source");
    graph.emplace<HostBuffers>().add("source", std::vector<float>(n, 2.0f)).put(board::kDartCount, std::uint32_t{3});
    Executor executor(runtime());
    EXPECT_THROW(executor.run(graph), std::logic_error);  // two writers
  }
}

TEST(Graph, RejectsMissingInputsCyclesAndDoubleWriters) {
  {
    Graph graph;
    graph.emplace<AddOne>("nowhere", "x", 4);
    Executor executor(runtime());
    EXPECT_THROW(executor.run(graph), std::logic_error);
  }
  {
    Graph graph;
    graph.emplace<AddOne>("x", "y", 4);
    graph.emplace<AddOne>("y", "x", 4);
    Executor executor(runtime());
    EXPECT_THROW(executor.run(graph), std::logic_error);
  }
  {
    Graph graph;
    graph.emplace<HostBuffers>().add("x", std::vector<float>(4));
    graph.emplace<HostBuffers>().add("x", std::vector<float>(4));
    Executor executor(runtime());
    EXPECT_THROW(executor.run(graph), std::logic_error);
  }
}

TEST(Graph, RefusesAllocationsPastTheDeviceMemoryLimit) {
  Runtime small(runtime().device());
  small.set_memory_limit(1 << 20);
  Graph graph;
  graph.emplace<HostBuffers>().add("big", std::vector<float>(1 << 20));
  Executor executor(small);
  EXPECT_THROW(executor.run(graph), Error);
}

}  // namespace
}  // namespace pastel::test
