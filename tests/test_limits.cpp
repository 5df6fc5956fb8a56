// The report's limit kernels compute what they claim: a copy, and the multiply-add chains' closed form.
#include <gtest/gtest.h>

#include <boost/compute/container/vector.hpp>
#include <cmath>

#include "tests/support.hpp"

namespace pastel::test {
namespace {

TEST(Limits, StreamCopyCopies) {
  Fresh fresh;
  const int count = fresh.integer(1, 5000);
  const auto values = fresh.floats(4 * static_cast<std::size_t>(count), -1.0f, 1.0f);
  auto& queue = runtime().queue();
  compute::vector<float> source(values.begin(), values.end(), queue), target(values.size(), runtime().context());
  auto kernel = runtime().programs().kernel("limits.cl", "stream_copy");
  kernel.set_args(source.get_buffer(), target.get_buffer(), count);
  queue.enqueue_1d_range_kernel(kernel, 0, static_cast<std::size_t>(count), 0).wait();
  std::vector<float> got(values.size());
  compute::copy(target.begin(), target.end(), got.begin(), queue);
  EXPECT_EQ(got, values);
}

TEST(Limits, MultiplyAddChainsFollowTheirRecurrence) {
  Fresh fresh;
  const int rounds = fresh.integer(1, 300), items = 64;
  const float a = fresh.uniform(0.5f, 0.99f), b = fresh.uniform(0.0f, 0.1f);
  auto& queue = runtime().queue();
  compute::vector<float> out(items, runtime().context());
  auto kernel = runtime().programs().kernel("limits.cl", "multiply_add_chains");
  kernel.set_args(rounds, a, b, out.get_buffer());
  queue.enqueue_1d_range_kernel(kernel, 0, items, 0).wait();
  std::vector<float> got(items);
  compute::copy(out.begin(), out.end(), got.begin(), queue);
  for (int i = 0; i < items; ++i) {
    double sum = 0;
    for (const double start : {0.0, 0.25, 0.5, 0.75}) {
      // x_r = a^r x_0 + b (1 - a^r) / (1 - a)
      const double x0 = i * 1e-6 + start, ar = std::pow(double(a), rounds);
      sum += 8 * (ar * x0 + b * (1 - ar) / (1 - a));
    }
    EXPECT_NEAR(got[i], sum, 1e-4 * std::max(1.0, std::abs(sum))) << "item " << i;
  }
}

}  // namespace
}  // namespace pastel::test
