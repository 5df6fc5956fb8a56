// Device buffers on a CPU device: the large ones are the tool's own 2 MiB-aligned, huge-page memory used in
// place by PoCL; what a kernel writes there reads back through OpenCL; small ones stay OpenCL's.
#include <cstdint>
#include <cstring>
#include <vector>

#include "host/device_memory.hpp"
#include "tests/support.hpp"

namespace pastel::test {
namespace {

TEST(DeviceMemory, LargeCpuBuffersAreHugePageHostMemoryUsedInPlace) {
  Runtime& device = runtime();
  ASSERT_EQ(device.device().type(), static_cast<cl_device_type>(CL_DEVICE_TYPE_CPU))
      << "the tests run on PoCL's CPU device";
  Fresh fresh;
  const std::size_t count =
      (std::size_t{3} << 20) / sizeof(std::uint32_t) + static_cast<std::size_t>(fresh.integer(1, 1000));
  const auto large = create_device_buffer(device.context(), device.device(), count * sizeof(std::uint32_t));
  EXPECT_NE(large.get_memory_flags() & CL_MEM_USE_HOST_PTR, 0u);
  const auto address = reinterpret_cast<std::uintptr_t>(large.get_info<void*>(CL_MEM_HOST_PTR));
  EXPECT_EQ(address % (std::uintptr_t{2} << 20), 0u);
  std::vector<std::uint32_t> values(count);
  for (auto& value : values) value = static_cast<std::uint32_t>(fresh.integer(0, 1 << 30));
  device.queue().enqueue_write_buffer(large, 0, count * sizeof(std::uint32_t), values.data());
  device.queue().finish();
  // In place: the write landed in the tool's memory itself, not in a copy PoCL would keep (and fault in).
  EXPECT_EQ(std::memcmp(reinterpret_cast<const void*>(address), values.data(), count * sizeof(std::uint32_t)), 0);
  std::vector<std::uint32_t> back(count);
  device.queue().enqueue_read_buffer(large, 0, count * sizeof(std::uint32_t), back.data());
  EXPECT_EQ(back, values);
  const auto small = create_device_buffer(device.context(), device.device(), 4096);
  EXPECT_EQ(small.get_memory_flags() & CL_MEM_USE_HOST_PTR, 0u);
}

// A released large buffer's memory goes to the next large buffer of about its size (at most twice it), as
// the last one left it; a buffer far smaller gets memory of its own; what is kept stays under 1 GiB, the
// oldest given back first, and all of it can be given back.
TEST(DeviceMemory, ReleasedLargeBuffersMemoryServesTheNextOfItsSize) {
  Runtime& device = runtime();
  Fresh fresh;
  release_kept_memory();  // what other tests of the process left
  EXPECT_EQ(kept_memory_bytes(), 0u);
  const std::size_t bytes =
      (static_cast<std::size_t>(fresh.integer(101, 120)) << 20) + static_cast<std::size_t>(fresh.integer(1, 4096));
  const std::uint32_t mark = static_cast<std::uint32_t>(fresh.integer(1, 1 << 30));
  std::uintptr_t first_address = 0;
  {
    const auto first = create_device_buffer(device.context(), device.device(), bytes);
    first_address = reinterpret_cast<std::uintptr_t>(first.get_info<void*>(CL_MEM_HOST_PTR));
    device.queue().enqueue_write_buffer(first, 0, sizeof(mark), &mark);
    device.queue().finish();
  }
  {
    const auto next = create_device_buffer(device.context(), device.device(), bytes - 4096);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(next.get_info<void*>(CL_MEM_HOST_PTR)), first_address);
    std::uint32_t left = 0;
    device.queue().enqueue_read_buffer(next, 0, sizeof(left), &left);
    EXPECT_EQ(left, mark) << "the memory as the last buffer left it";
  }
  const auto much_smaller = create_device_buffer(device.context(), device.device(), bytes / 2 - (std::size_t{4} << 20));
  EXPECT_NE(reinterpret_cast<std::uintptr_t>(much_smaller.get_info<void*>(CL_MEM_HOST_PTR)), first_address);
  EXPECT_GE(kept_memory_bytes(), bytes);
  // Buffers of 600 and 900 MiB, released in turn (neither can take a kept block): the kept bytes never pass
  // 1 GiB, the oldest block given back first, so a buffer of the first one's size gets memory anew (zeroed
  // by the system, or filled by a sanitizer's allocator), not the first one's.
  for (const std::size_t mib : {600, 900}) {
    create_device_buffer(device.context(), device.device(), mib << 20);
    EXPECT_LE(kept_memory_bytes(), std::size_t{1} << 30);
  }
  const auto after = create_device_buffer(device.context(), device.device(), bytes);
  std::uint32_t found = mark;
  device.queue().enqueue_read_buffer(after, 0, sizeof(found), &found);
  EXPECT_NE(found, mark) << "the oldest block was given back";
  release_kept_memory();
  EXPECT_EQ(kept_memory_bytes(), 0u);
}

}  // namespace
}  // namespace pastel::test
