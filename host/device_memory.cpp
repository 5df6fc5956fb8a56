#include "host/device_memory.hpp"

#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <map>
#include <mutex>
#include <vector>

namespace pastel {

namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;
// Released memory kept for later buffers, at most: a pastel render at 1920x1080 holds 800 MiB at its peak.
constexpr std::size_t kMostKeptBytes = std::size_t{1} << 30;

// Large blocks whose buffers were released, kept for the next buffers of about their size: a block the
// system hands out anew is zeroed page by page at its first touch, which took a fifth of a render's processor
// time in a process rendering one photo after another (perf: the kernel's clear_page), where a kept block is
// used as it is (a buffer's first contents are undefined in OpenCL, so no kernel reads what it did not write).
class KeptBlocks {
 public:
  // A block of at least `bytes` and at most twice as many, or nullptr.
  void* take(std::size_t bytes, std::size_t* taken_bytes) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto found = blocks_.lower_bound(bytes);
    if (found == blocks_.end() || found->first > 2 * bytes) return nullptr;
    void* memory = found->second.memory;
    *taken_bytes = found->first;
    kept_bytes_ -= found->first;
    blocks_.erase(found);
    return memory;
  }
  // Keeps `memory`, giving the oldest kept blocks back to the system while the total would pass the bound:
  // a process that goes on to photos of another size keeps blocks of that size.
  void give(void* memory, std::size_t bytes) {
    std::vector<void*> released;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (bytes > kMostKeptBytes) {
        released.push_back(memory);
      } else {
        while (kept_bytes_ + bytes > kMostKeptBytes) {
          auto oldest = blocks_.begin();
          for (auto it = blocks_.begin(); it != blocks_.end(); ++it)
            if (it->second.order < oldest->second.order) oldest = it;
          released.push_back(oldest->second.memory);
          kept_bytes_ -= oldest->first;
          blocks_.erase(oldest);
        }
        blocks_.emplace(bytes, Kept{memory, next_order_++});
        kept_bytes_ += bytes;
      }
    }
    for (void* block : released) std::free(block);
  }
  void release_all() {
    std::multimap<std::size_t, Kept> released;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      released.swap(blocks_);
      kept_bytes_ = 0;
    }
    for (const auto& [bytes, kept] : released) std::free(kept.memory);
  }
  std::size_t kept_bytes() {
    std::lock_guard<std::mutex> lock(mutex_);
    return kept_bytes_;
  }

 private:
  struct Kept {
    void* memory;
    std::uint64_t order;  // when it was kept
  };
  std::mutex mutex_;
  std::multimap<std::size_t, Kept> blocks_;
  std::size_t kept_bytes_ = 0;
  std::uint64_t next_order_ = 0;
};

// Never destroyed: OpenCL may release a buffer, and call back, while the process exits.
KeptBlocks& kept_blocks() {
  static KeptBlocks* blocks = new KeptBlocks;
  return *blocks;
}

struct Block {
  void* memory;
  std::size_t bytes;
};

void CL_CALLBACK keep_host_memory(cl_mem, void* block) {
  const Block* released = static_cast<const Block*>(block);
  kept_blocks().give(released->memory, released->bytes);
  delete released;
}

}  // namespace

void release_kept_memory() { kept_blocks().release_all(); }

std::size_t kept_memory_bytes() { return kept_blocks().kept_bytes(); }

boost::compute::buffer create_device_buffer(const boost::compute::context& context,
                                            const boost::compute::device& device, std::size_t bytes) {
  if (device.type() != CL_DEVICE_TYPE_CPU || bytes < kHugePage) return boost::compute::buffer(context, bytes);
  std::size_t block_bytes = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* memory = kept_blocks().take(block_bytes, &block_bytes);
  if (memory == nullptr) {
    memory = std::aligned_alloc(kHugePage, block_bytes);
    if (memory == nullptr) return boost::compute::buffer(context, bytes);
    ::madvise(memory, block_bytes, MADV_HUGEPAGE);  // advice: without it the memory is ordinary pages
  }
  cl_int status = CL_SUCCESS;
  cl_mem buffer = clCreateBuffer(context.get(), CL_MEM_READ_WRITE | CL_MEM_USE_HOST_PTR, bytes, memory, &status);
  if (status != CL_SUCCESS) {
    kept_blocks().give(memory, block_bytes);
    BOOST_THROW_EXCEPTION(boost::compute::opencl_error(status));
  }
  auto* block = new Block{memory, block_bytes};
  status = clSetMemObjectDestructorCallback(buffer, keep_host_memory, block);
  if (status != CL_SUCCESS) {
    delete block;
    clReleaseMemObject(buffer);
    kept_blocks().give(memory, block_bytes);
    BOOST_THROW_EXCEPTION(boost::compute::opencl_error(status));
  }
  return boost::compute::buffer(buffer, false);
}

}  // namespace pastel
