#pragma once
#include <algorithm>
#include <boost/compute/command_queue.hpp>
#include <boost/compute/context.hpp>
#include <boost/compute/device.hpp>
#include <string>
#include <vector>

#include "host/program_cache.hpp"

namespace pastel {

struct DeviceEntry {
  int index;  // position in the flat list across platforms, as `pastel devices` prints it
  std::string platform;
  boost::compute::device device;
};

std::vector<DeviceEntry> list_devices();

// spec: "" (first GPU, else first CPU), an index, "cpu", "gpu", or a substring of the device or platform name.
boost::compute::device choose_device(const std::string& spec);

// Several devices: choose_device's specs separated by commas ("0,1", "gpu,cpu"); one device listed twice,
// or an empty entry, is refused.
std::vector<boost::compute::device> choose_devices(const std::string& specs);

std::string describe_device(const boost::compute::device& device);

// Whether the queue may run commands in any order their wait lists allow. The executor orders every
// command by events, so pictures do not depend on it; the tests render on both.
enum class QueueOrder { InOrder, OutOfOrder };

// One device, its context, a profiling queue and the program cache: what every stage runs on.
class Runtime {
 public:
  explicit Runtime(const boost::compute::device& device, QueueOrder order = QueueOrder::InOrder);
  explicit Runtime(const std::string& device_spec, QueueOrder order = QueueOrder::InOrder)
      : Runtime(choose_device(device_spec), order) {}

  const boost::compute::device& device() const { return device_; }
  boost::compute::context& context() { return context_; }
  boost::compute::command_queue& queue() { return queue_; }
  ProgramCache& programs() { return programs_; }
  // Device memory the executor may allocate: the device's own size, and on a CPU device (whose "global
  // memory" PoCL reports as all of RAM, shared with the host's own copies) at most three quarters of the
  // memory available now (shared among the CPU devices of a run: share_host_memory); lower when set (to try
  // how a smaller device copes with an image).
  std::size_t memory_limit() const { return memory_limit_; }
  void set_memory_limit(std::size_t bytes) { memory_limit_ = std::min<std::size_t>(bytes, memory_limit_); }

 private:
  boost::compute::device device_;
  boost::compute::context context_;
  boost::compute::command_queue queue_;
  ProgramCache programs_;
  std::size_t memory_limit_;
};

// CPU devices take their memory from the same RAM: with several in one run, each one's limit becomes its
// share (three quarters of the memory available now, divided among them), so that together they stay within
// what one would take alone.
void share_host_memory(const std::vector<Runtime*>& runtimes);

}  // namespace pastel
