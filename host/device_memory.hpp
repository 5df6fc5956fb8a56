#pragma once
#include <boost/compute/core.hpp>
#include <cstddef>

namespace pastel {

// A device buffer of `bytes`. On a CPU device (PoCL's, whose device memory is host memory) a large buffer is
// host memory of the tool's own, aligned to 2 MiB and marked for transparent huge pages (madvise), handed
// to OpenCL with CL_MEM_USE_HOST_PTR: PoCL computes in it where it lies, and its first touch faults one
// 2 MiB page where it faulted 512 of 4 KiB (a pastel render at 1024x678 took 100 000 page faults, at a few
// microseconds each in a virtual machine). When OpenCL releases the buffer, its memory is kept for the next
// large buffer of about its size (at most twice it), as it was left: memory the system hands out anew is
// zeroed at its first touch, a fifth of a render's time in a process rendering photo after photo. At most
// 1 GiB is kept, the oldest blocks given back first; it is host memory no buffer holds, so the executor's
// device memory limit does not count it. Smaller buffers, and every buffer of other devices, are OpenCL's own.
boost::compute::buffer create_device_buffer(const boost::compute::context& context,
                                            const boost::compute::device& device, std::size_t bytes);

// Gives every kept block back to the system: a long-lived process done with its photos, or a test that
// starts from none.
void release_kept_memory();
// The bytes kept now.
std::size_t kept_memory_bytes();

}  // namespace pastel
