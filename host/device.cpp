#include "host/device.hpp"

#include <algorithm>
#include <boost/compute/system.hpp>
#include <cctype>
#include <cstdlib>
#include <mutex>

#include "host/error.hpp"
#include "host/memory_budget.hpp"

namespace pastel {
namespace compute = boost::compute;

namespace {

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

bool is_index(const std::string& spec) {
  return !spec.empty() && std::all_of(spec.begin(), spec.end(), [](unsigned char c) { return std::isdigit(c); });
}

// PoCL compiles a work-group function for every (kernel, local size) it is launched with, and once more for
// any local size when a program's binary is read (what the program cache keeps on disk): twice the compiler
// time of a cold start, for work-group functions that run as fast as the specialised ones on these kernels
// (bench/README.md, "Cold and warm start"). The generic one alone is used where the user has not chosen.
void use_generic_work_group_functions() {
  static std::once_flag once;
  std::call_once(once, [] { ::setenv("POCL_WORK_GROUP_SPECIALIZATION", "0", 0); });
}

}  // namespace

std::vector<DeviceEntry> list_devices() {
  use_generic_work_group_functions();
  std::vector<DeviceEntry> entries;
  std::vector<compute::platform> platforms;
  try {
    platforms = compute::system::platforms();
  } catch (const compute::opencl_error&) {
    // The ICD loader reports "no platform" as an error; for us it is an empty list.
  }
  for (const auto& platform : platforms) {
    std::vector<compute::device> devices;
    try {
      devices = platform.devices();
    } catch (const compute::opencl_error&) {
      continue;
    }
    for (const auto& device : devices) {
      entries.push_back({static_cast<int>(entries.size()), platform.name(), device});
    }
  }
  return entries;
}

compute::device choose_device(const std::string& spec) {
  const auto entries = list_devices();
  if (entries.empty()) {
    throw Error("no OpenCL device found; install a driver, e.g. `apt-get install pocl-opencl-icd` for the CPU");
  }
  const auto by_type = [&](cl_device_type type) -> const DeviceEntry* {
    for (const auto& entry : entries) {
      if (entry.device.type() & type) return &entry;
    }
    return nullptr;
  };
  const std::string wanted = lower(spec);
  if (wanted.empty()) {
    if (const auto* gpu = by_type(CL_DEVICE_TYPE_GPU)) return gpu->device;
    if (const auto* cpu = by_type(CL_DEVICE_TYPE_CPU)) return cpu->device;
    return entries.front().device;
  }
  if (wanted == "gpu" || wanted == "cpu") {
    const auto* found = by_type(wanted == "gpu" ? CL_DEVICE_TYPE_GPU : CL_DEVICE_TYPE_CPU);
    if (!found) throw Error("no OpenCL " + wanted + " device found (see `pastel devices`)");
    return found->device;
  }
  if (is_index(wanted)) {
    // More digits than any count of devices: out of range without converting (stoul would throw).
    const auto index = wanted.size() > 9 ? entries.size() : std::stoul(wanted);
    if (index >= entries.size()) {
      throw Error("device index " + spec + " is out of range: " + std::to_string(entries.size()) +
                  " device(s) found (see `pastel devices`)");
    }
    return entries[index].device;
  }
  for (const auto& entry : entries) {
    if (lower(entry.device.name()).find(wanted) != std::string::npos ||
        lower(entry.platform).find(wanted) != std::string::npos) {
      return entry.device;
    }
  }
  throw Error("no OpenCL device matches '" + spec + "' (see `pastel devices`)");
}

std::vector<compute::device> choose_devices(const std::string& specs) {
  std::vector<compute::device> chosen;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = specs.find(',', begin);
    const std::string spec = specs.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
    if (spec.empty() && (comma != std::string::npos || !chosen.empty())) {
      throw Error("'" + specs + "' has an empty entry (devices are separated by single commas)");
    }
    const compute::device device = choose_device(spec);
    for (const auto& earlier : chosen) {
      if (earlier.id() == device.id()) throw Error("'" + specs + "' names device '" + device.name() + "' twice");
    }
    chosen.push_back(device);
    if (comma == std::string::npos) return chosen;
    begin = comma + 1;
  }
}

std::string describe_device(const compute::device& device) {
  const char* type = (device.type() & CL_DEVICE_TYPE_GPU) ? "GPU" : (device.type() & CL_DEVICE_TYPE_CPU) ? "CPU" : "other";
  return device.name() + " (" + type + ", " + device.platform().name() + ", " +
         std::to_string(device.compute_units()) + " compute units, " +
         std::to_string(device.global_memory_size() >> 20) + " MiB)";
}

namespace {
bool uses_host_memory(const compute::device& device) { return (device.type() & CL_DEVICE_TYPE_CPU) != 0; }
// What the CPU devices of a run may take of the memory available: the rest is the host's own copies.
std::size_t host_memory_share(std::size_t available) { return available / 4 * 3; }
}  // namespace

Runtime::Runtime(const compute::device& device, QueueOrder order)
    : device_(device),
      context_(device),
      queue_(context_, device,
             compute::command_queue::enable_profiling |
                 (order == QueueOrder::OutOfOrder ? compute::command_queue::enable_out_of_order_execution : 0)),
      programs_(context_),
      memory_limit_(device.global_memory_size()) {
  const std::size_t available = available_memory();
  if (uses_host_memory(device) && available > 0) memory_limit_ = std::min(memory_limit_, host_memory_share(available));
}

void share_host_memory(const std::vector<Runtime*>& runtimes) {
  const std::size_t available = available_memory();
  const auto sharing = static_cast<std::size_t>(std::count_if(
      runtimes.begin(), runtimes.end(), [](const Runtime* runtime) { return uses_host_memory(runtime->device()); }));
  if (sharing < 2 || available == 0) return;
  for (Runtime* runtime : runtimes) {
    if (uses_host_memory(runtime->device())) runtime->set_memory_limit(host_memory_share(available) / sharing);
  }
}

}  // namespace pastel
