#include "host/device_memory.hpp"

#include <sys/mman.h>

#include <cstdlib>

namespace pastel {

namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;

void CL_CALLBACK free_host_memory(cl_mem, void* memory) { std::free(memory); }

}  // namespace

boost::compute::buffer create_device_buffer(const boost::compute::context& context,
                                            const boost::compute::device& device, std::size_t bytes) {
  if (device.type() != CL_DEVICE_TYPE_CPU || bytes < kHugePage) return boost::compute::buffer(context, bytes);
  const std::size_t whole_pages = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* memory = std::aligned_alloc(kHugePage, whole_pages);
  if (memory == nullptr) return boost::compute::buffer(context, bytes);
  ::madvise(memory, whole_pages, MADV_HUGEPAGE);  // advice: without it the memory is ordinary pages
  cl_int status = CL_SUCCESS;
  cl_mem buffer = clCreateBuffer(context.get(), CL_MEM_READ_WRITE | CL_MEM_USE_HOST_PTR, bytes, memory, &status);
  if (status != CL_SUCCESS) {
    std::free(memory);
    BOOST_THROW_EXCEPTION(boost::compute::opencl_error(status));
  }
  status = clSetMemObjectDestructorCallback(buffer, free_host_memory, memory);
  if (status != CL_SUCCESS) {
    clReleaseMemObject(buffer);
    std::free(memory);
    BOOST_THROW_EXCEPTION(boost::compute::opencl_error(status));
  }
  return boost::compute::buffer(buffer, false);
}

}  // namespace pastel
