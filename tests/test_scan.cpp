// The device prefix sum against std::exclusive_scan, on random counts around the block size.
#include <gtest/gtest.h>

#include <numeric>

#include "pipeline/stages/stage_util.hpp"
#include "tests/support.hpp"

namespace pastel::test {
namespace {

class ScanStage : public Stage {
 public:
  explicit ScanStage(std::size_t count) : Stage("scan", {"values"}, {"sums", "totals"}), count_(count) {}
  std::vector<BufferSpec> specs(const Blackboard&) const override {
    return {{"sums", count_ * sizeof(cl_uint)}, {"totals", scan_block_count(count_) * sizeof(cl_uint)}};
  }
  void run(StageContext& context) override {
    exclusive_scan(context, context.buffer("values"), context.buffer("sums"), context.buffer("totals"), count_);
  }

 private:
  std::size_t count_;
};

TEST(Scan, MatchesTheSequentialScan) {
  Fresh fresh;
  for (const std::size_t count : {std::size_t{1}, kScanBlock - 1, kScanBlock, kScanBlock + 1,
                                  static_cast<std::size_t>(fresh.integer(2, 10)) * kScanBlock +
                                      static_cast<std::size_t>(fresh.integer(0, 1023))}) {
    std::vector<cl_uint> values(count);
    for (auto& v : values) v = static_cast<cl_uint>(fresh.integer(0, 3));
    Graph graph;
    graph.emplace<HostBuffers>().add("values", values);
    graph.emplace<ScanStage>(count);
    auto executor = run_all(graph);
    std::vector<cl_uint> want(count);
    std::exclusive_scan(values.begin(), values.end(), want.begin(), cl_uint{0});
    EXPECT_EQ(read<cl_uint>(executor, "sums"), want) << count << " values";
  }
}

}  // namespace
}  // namespace pastel::test
