// The stage graph: ordering, validation, buffer reuse by lifetime, per-stage timing.
#include "host/error.hpp"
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
    context.queue().enqueue_read_buffer(context.buffer(in_), 0, n_ * sizeof(float), values.data());
    for (auto& v : values) v += 1.0f;
    context.record(context.queue().enqueue_write_buffer(context.buffer(out_), 0, n_ * sizeof(float), values.data()));
  }

 private:
  std::string in_, out_;
  std::size_t n_;
};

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
