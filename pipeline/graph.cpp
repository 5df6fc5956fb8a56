#include "pipeline/graph.hpp"

#include <algorithm>
#include <boost/compute/exception/opencl_error.hpp>
#include <chrono>
#include <set>

#include "host/device_memory.hpp"
#include "host/error.hpp"

namespace pastel {

namespace {
double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}
}  // namespace

compute::buffer& StageContext::buffer(const std::string& name) {
  const auto found = buffers_.find(name);
  if (found == buffers_.end()) throw std::logic_error("stage '" + stage_ + "' did not declare buffer '" + name + "'");
  return *found->second;
}

void StageContext::require_declared(const std::vector<std::string>& declared, const char* key, const char* access) const {
  if (std::find(declared.begin(), declared.end(), key) == declared.end()) {
    throw std::logic_error("stage '" + stage_ + "' may not " + access + " blackboard entry '" + key + "' it did not declare");
  }
}

compute::buffer StageContext::table(const void* data, std::size_t bytes) {
  try {
    compute::buffer created(runtime_.context(), std::max<std::size_t>(bytes, 4));
    write(created, 0, bytes, data);
    return created;
  } catch (const compute::opencl_error& error) {
    throw_opencl_error(stage_, "clCreateBuffer(table)", error.error_code());
  }
}

compute::kernel StageContext::kernel(const std::string& file, const std::string& name, const std::string& options) {
  return runtime_.programs().kernel(file, name, options);
}

compute::wait_list StageContext::next_waits() const {
  compute::wait_list waits;
  if (!events_.empty()) {
    waits.insert(events_.back());
  } else {
    for (const auto& event : wait_for_) waits.insert(event);
  }
  return waits;
}

void StageContext::record(const compute::event& event, const std::string& label) {
  events_.push_back(event);
  labels_.push_back(label);
}

namespace {
// Work-group sizes for launches that name none, fixed so that a kernel compiles once whatever the image size.
// A CPU device runs a group as one task, vectorized along x: large 1-D groups and whole runs of a row keep
// the per-group cost small (PoCL picked groups of 250 to 4000 by itself). A GPU takes the usual 256.
struct LocalSizes {
  std::size_t one_d;
  std::size_t two_d[2];
};
constexpr LocalSizes kCpuLocalSizes{1024, {256, 1}};
constexpr LocalSizes kGpuLocalSizes{256, {32, 8}};
constexpr std::size_t kLargeRange = 65536;
constexpr std::size_t kLeastPaddedGroup = 16;
}  // namespace

void StageContext::launch(const compute::kernel& kernel, std::size_t global_x, std::size_t global_y, std::size_t local_x,
                          std::size_t local_y) {
  if (global_x == 0) return;
  const cl_uint dims = global_y == 0 ? 1 : 2;
  if (local_x == 0) {
    const bool cpu = (runtime_.device().type() & CL_DEVICE_TYPE_CPU) != 0;
    const auto& defaults = cpu ? kCpuLocalSizes : kGpuLocalSizes;
    local_x = dims == 1 ? defaults.one_d : defaults.two_d[0];
    local_y = dims == 1 ? 1 : defaults.two_d[1];
    // A kernel that needs many registers may allow smaller groups on a GPU.
    std::size_t most = 0;
    clGetKernelWorkGroupInfo(kernel.get(), runtime_.device().id(), CL_KERNEL_WORK_GROUP_SIZE, sizeof(most), &most,
                             nullptr);
    while (most > 0 && local_x * local_y > most) (local_y > 1 ? local_y : local_x) /= 2;
  }
  const auto round_up = [](std::size_t n, std::size_t m) { return (n + m - 1) / m * m; };
  const std::size_t local[2] = {local_x, local_y == 0 ? 1 : local_y};
  std::size_t global[2] = {round_up(global_x, local[0]), round_up(global_y == 0 ? 1 : global_y, local[1])};
  // PoCL compiles a kernel apart for ranges under 65536 work-items: a 1-D range of more than one item (darts,
  // regions, pixels, whose counts follow the photo) runs as a large one, its extra items returning at their
  // bounds check, so that no photo compiles the other kind. Not with groups under 16 items: those are the
  // thick filter's lines, rows and columns, thousands at most, where the padding would cost thousands of
  // empty groups a pass (the filter took twice as long). A serial kernel runs as its one item.
  if (dims == 1 && global_x > 1 && local[0] >= kLeastPaddedGroup) {
    global[0] = std::max(global[0], round_up(kLargeRange, local[0]));
  }
  const auto waits = next_waits();
  cl_event raw = nullptr;
  const cl_int status = clEnqueueNDRangeKernel(runtime_.queue().get(), kernel.get(), dims, nullptr, global, local,
                                               static_cast<cl_uint>(waits.size()), waits.get_event_ptr(), &raw);
  if (status != CL_SUCCESS) throw_opencl_error(stage_, "clEnqueueNDRangeKernel(" + kernel.name() + ")", status);
  record(compute::event(raw, false), kernel.name());
}

template <class Enqueue>
void StageContext::transfer(const char* call, const Enqueue& enqueue) {
  try {
    record(enqueue(next_waits()), "transfers");
  } catch (const compute::opencl_error& error) {
    throw_opencl_error(stage_, call, error.error_code());
  }
}

void StageContext::write(compute::buffer& buffer, std::size_t offset, std::size_t bytes, const void* data) {
  if (bytes == 0) return;
  transfer("clEnqueueWriteBuffer", [&](const compute::wait_list& waits) {
    return runtime_.queue().enqueue_write_buffer(buffer, offset, bytes, data, waits);
  });
}

void StageContext::read(compute::buffer& buffer, std::size_t offset, std::size_t bytes, void* data) {
  if (bytes == 0) return;
  transfer("clEnqueueReadBuffer", [&](const compute::wait_list& waits) {
    return runtime_.queue().enqueue_read_buffer(buffer, offset, bytes, data, waits);
  });
}

compute::event StageContext::read_async(compute::buffer& buffer, std::size_t offset, std::size_t bytes, void* data) {
  transfer("clEnqueueReadBuffer", [&](const compute::wait_list& waits) {
    return runtime_.queue().enqueue_read_buffer_async(buffer, offset, bytes, data, waits);
  });
  return events_.back();
}

void StageContext::fill(compute::buffer& buffer, const void* pattern, std::size_t pattern_bytes, std::size_t offset,
                        std::size_t bytes) {
  if (bytes == 0) return;
  transfer("clEnqueueFillBuffer", [&](const compute::wait_list& waits) {
    return runtime_.queue().enqueue_fill_buffer(buffer, pattern, pattern_bytes, offset, bytes, waits);
  });
}

void StageContext::copy(compute::buffer& from, compute::buffer& to, std::size_t from_offset, std::size_t to_offset,
                        std::size_t bytes) {
  if (bytes == 0) return;
  transfer("clEnqueueCopyBuffer", [&](const compute::wait_list& waits) {
    return runtime_.queue().enqueue_copy_buffer(from, to, from_offset, to_offset, bytes, waits);
  });
}

const void* StageContext::map_read(compute::buffer& buffer, std::size_t offset, std::size_t bytes) {
  const auto waits = next_waits();
  cl_int status = CL_SUCCESS;
  cl_event raw = nullptr;
  void* mapped = clEnqueueMapBuffer(runtime_.queue().get(), buffer.get(), CL_TRUE, CL_MAP_READ, offset, bytes,
                                    static_cast<cl_uint>(waits.size()), waits.get_event_ptr(), &raw, &status);
  if (status != CL_SUCCESS) throw_opencl_error(stage_, "clEnqueueMapBuffer", status);
  record(compute::event(raw, false), "transfers");
  mapped_.emplace_back(buffer, mapped);
  return mapped;
}

void StageContext::unmap_all() {
  while (!mapped_.empty()) {
    const auto [buffer, mapped] = mapped_.back();
    mapped_.pop_back();
    const auto waits = next_waits();
    cl_event raw = nullptr;
    const cl_int status = clEnqueueUnmapMemObject(runtime_.queue().get(), buffer.get(), mapped,
                                                  static_cast<cl_uint>(waits.size()), waits.get_event_ptr(), &raw);
    if (status != CL_SUCCESS) throw_opencl_error(stage_, "clEnqueueUnmapMemObject", status);
    record(compute::event(raw, false), "transfers");
  }
}

// Only where the stage failed: the render is abandoned, so an unmap that fails too is not reported.
StageContext::~StageContext() {
  for (const auto& [buffer, mapped] : mapped_)
    clEnqueueUnmapMemObject(runtime_.queue().get(), buffer.get(), mapped, 0, nullptr, nullptr);
}

void StageContext::host_work(const std::function<void()>& work) {
  const auto start = std::chrono::steady_clock::now();
  work();
  host_ms_ += elapsed_ms(start);
  host_spans_.emplace_back(start, std::chrono::steady_clock::now());
}

Stage& Graph::add(std::unique_ptr<Stage> stage) {
  stages_.push_back(std::move(stage));
  return *stages_.back();
}

std::vector<ProgramKey> Graph::programs() const {
  std::vector<ProgramKey> all;
  for (const auto& stage : stages_) add_programs(all, stage->programs());
  return all;
}

std::pair<double, const Stage*> Graph::reference_seconds() const {
  double total = 0.0, most = 0.0;
  const Stage* heaviest = nullptr;
  for (const auto& stage : stages_) {
    const double seconds = stage->reference_seconds();
    total += seconds;
    if (seconds > most) most = seconds, heaviest = stage.get();
  }
  return {total, heaviest};
}

std::vector<Stage*> Executor::order(const Graph& graph) const {
  const auto& stages = graph.stages();
  std::vector<std::set<std::size_t>> needs(stages.size());
  // Buffers and blackboard entries alike: one writer each, written before any stage reads them.
  const auto add_edges = [&](const char* what, const std::vector<std::string>& (Stage::*outputs)() const,
                             const std::vector<std::string>& (Stage::*inputs)() const) {
    std::map<std::string, std::size_t> producer;
    for (std::size_t i = 0; i < stages.size(); ++i) {
      for (const auto& name : ((*stages[i]).*outputs)()) {
        if (!producer.emplace(name, i).second) throw std::logic_error(std::string("two stages write ") + what + " '" + name + "'");
      }
    }
    for (std::size_t i = 0; i < stages.size(); ++i) {
      for (const auto& name : ((*stages[i]).*inputs)()) {
        const auto found = producer.find(name);
        if (found == producer.end()) {
          throw std::logic_error("stage '" + stages[i]->name() + "' reads " + what + " '" + name + "' that no stage writes");
        }
        needs[i].insert(found->second);
      }
    }
  };
  add_edges("buffer", &Stage::outputs, &Stage::inputs);
  add_edges("blackboard entry", &Stage::board_outputs, &Stage::board_inputs);
  // Kahn's algorithm, always taking the earliest-added ready stage, so the order is stable.
  std::vector<Stage*> ordered;
  std::vector<bool> done(stages.size(), false);
  while (ordered.size() < stages.size()) {
    bool progressed = false;
    for (std::size_t i = 0; i < stages.size() && !progressed; ++i) {
      if (done[i] || !std::all_of(needs[i].begin(), needs[i].end(), [&](std::size_t j) { return done[j]; })) continue;
      done[i] = true;
      ordered.push_back(stages[i].get());
      progressed = true;
    }
    if (!progressed) throw std::logic_error("the stage graph has a cycle");
  }
  return ordered;
}

Executor::Executor(Placement placement)
    : placement_(std::move(placement)), pools_(placement_.devices().size()) {}

std::vector<double> Executor::device_clock_offsets(std::chrono::steady_clock::time_point start) {
  std::vector<double> offsets;
  for (auto* runtime : placement_.devices()) {
    try {
      const auto enqueued = std::chrono::steady_clock::now();
      const compute::event marker = runtime->queue().enqueue_marker();
      marker.wait();
      const auto queued = static_cast<double>(marker.get_profiling_info<cl_ulong>(CL_PROFILING_COMMAND_QUEUED));
      offsets.push_back(std::chrono::duration<double, std::nano>(enqueued - start).count() - queued);
    } catch (const compute::opencl_error& error) {
      throw_opencl_error("executor", "clEnqueueMarkerWithWaitList", error.error_code());
    }
  }
  return offsets;
}

Executor::Pooled Executor::acquire(std::size_t device, std::size_t bytes, const std::string& name) {
  bytes = std::max<std::size_t>(bytes, 4);
  auto& pool = pools_[device];
  // Best fit among freed buffers, but never waste more than half of one.
  const auto found = pool.free.lower_bound(bytes);
  if (found != pool.free.end() && found->first <= 2 * bytes) {
    Pooled reused = found->second;
    pool.free.erase(found);
    return reused;
  }
  Runtime& runtime = *placement_.devices()[device];
  const auto& cl_device = runtime.device();
  if (bytes > cl_device.get_info<cl_ulong>(CL_DEVICE_MAX_MEM_ALLOC_SIZE) ||
      pool.allocated_bytes + bytes > runtime.memory_limit()) {
    throw Error("the image needs more memory than device '" + cl_device.name() + "' can hold (buffer '" + name +
                "' of " + std::to_string(bytes >> 20) + " MiB on top of " + std::to_string(pool.allocated_bytes >> 20) +
                " MiB, limit " + std::to_string(runtime.memory_limit() >> 20) + " MiB); try a smaller image");
  }
  try {
    compute::buffer created = create_device_buffer(runtime.context(), cl_device, bytes);
    pool.allocated_bytes += bytes;
    pool.peak_bytes = std::max(pool.peak_bytes, pool.allocated_bytes);
    return {created, {}};
  } catch (const compute::opencl_error& error) {
    throw_opencl_error("executor", "clCreateBuffer(" + name + ")", error.error_code());
  }
}

Executor::Copy& Executor::copy_on(std::size_t device, const std::string& name, TransferLog& log) {
  Live& live = live_.at(name);
  const auto existing = live.copies.find(device);
  if (existing != live.copies.end()) return existing->second;
  Copy& home = live.copies.at(live.home);
  const std::size_t bytes = std::max<std::size_t>(specs_.at(name).bytes, 4);
  Pooled target = acquire(device, bytes, name);
  Runtime& from = *placement_.devices()[live.home];
  Runtime& to = *placement_.devices()[device];
  auto staging = std::make_shared<std::vector<unsigned char>>(bytes);
  staging_.push_back(staging);
  try {
    compute::wait_list after_writer;
    if (home.ready.get()) after_writer.insert(home.ready);
    // Devices of different contexts cannot wait on each other's events, so the host waits for the read
    // before it enqueues the write. (A user event completed by a thread once the read is done would keep
    // the host free, but PoCL 3.1 deadlocks completing a user event whose waiter is on its basic device.)
    const compute::event read = from.queue().enqueue_read_buffer_async(home.buffer, 0, bytes, staging->data(), after_writer);
    home.users.push_back(read);
    read.wait();
    compute::wait_list before_write;
    for (const auto& user : target.users) before_write.insert(user);
    const compute::event write = to.queue().enqueue_write_buffer_async(target.buffer, 0, bytes, staging->data(), before_write);
    to.queue().flush();
    log.push_back({name, live.home, read});
    log.push_back({name, device, write});
    return live.copies.emplace(device, Copy{target.buffer, write, {}}).first->second;
  } catch (const compute::opencl_error& error) {
    throw_opencl_error("executor", "copying '" + name + "' to device '" + to.device().name() + "'", error.error_code());
  }
}

void Executor::release(const std::string& name) {
  const auto found = live_.find(name);
  if (found == live_.end()) return;
  for (auto& [device, copy] : found->second.copies) {
    if (copy.ready.get()) copy.users.push_back(copy.ready);
    pools_[device].free.emplace(copy.buffer.size(), Pooled{copy.buffer, std::move(copy.users)});
  }
  live_.erase(found);
}

RunReport Executor::run(Graph& graph) {
  const auto start = std::chrono::steady_clock::now();
  const auto stages = order(graph);
  const auto& devices = placement_.devices();

  std::map<std::string, std::size_t> last_use;
  for (std::size_t i = 0; i < stages.size(); ++i) {
    for (const auto* names : {&stages[i]->outputs(), &stages[i]->inputs()})
      for (const auto& name : *names) last_use[name] = i;
  }
  const std::set<std::string> kept(graph.kept().begin(), graph.kept().end());

  std::vector<std::vector<compute::event>> events(stages.size());
  std::vector<StageTiming> timings(stages.size());
  std::vector<std::vector<std::string>> labels(stages.size());
  std::vector<TransferLog> transfers(devices.size());
  const auto clock_offsets = device_clock_offsets(start);
  std::vector<std::vector<StageContext::HostSpan>> host_spans(stages.size());
  for (std::size_t i = 0; i < stages.size(); ++i) {
    Stage& stage = *stages[i];
    const std::size_t device = placement_.device_for(stage);
    std::map<std::string, compute::buffer*> buffers;
    std::vector<compute::event> wait_for;
    for (const auto& name : stage.inputs()) {
      if (stage.holds_only(name) && !live_.at(name).copies.count(device)) continue;
      Copy& copy = copy_on(device, name, transfers[device]);
      buffers[name] = &copy.buffer;
      if (copy.ready.get()) wait_for.push_back(copy.ready);
    }
    for (const auto& spec : stage.specs(board_)) {
      specs_[spec.name] = spec;
      auto pooled = acquire(device, spec.bytes, spec.name);
      wait_for.insert(wait_for.end(), pooled.users.begin(), pooled.users.end());
      live_.erase(spec.name);
      Live& live = live_[spec.name];
      live.home = device;
      buffers[spec.name] = &live.copies.emplace(device, Copy{pooled.buffer, {}, {}}).first->second.buffer;
    }
    StageContext context(*devices[device], board_, stage, std::move(buffers), std::move(wait_for));
    try {
      stage.run(context);
      context.unmap_all();
      devices[device]->queue().flush();
    } catch (const compute::opencl_error& error) {
      throw_opencl_error(placement_.stage_name(stage), "an OpenCL call", error.error_code());
    }
    events[i] = context.events();
    labels[i] = context.labels();
    host_spans[i] = context.host_spans();
    if (!events[i].empty()) {
      const auto& last = events[i].back();
      for (const auto& name : stage.outputs()) live_.at(name).copies.at(device).ready = last;
      for (const auto& name : stage.inputs()) {
        auto& copies = live_.at(name).copies;
        if (copies.count(device)) copies.at(device).users.push_back(last);
      }
    }
    timings[i].name = placement_.stage_name(stage);
    timings[i].device = device;
    timings[i].host_ms = context.host_ms();

    if (keep_everything_) continue;
    for (const auto& [name, last] : last_use) {
      if (last == i && !kept.count(name)) release(name);
    }
  }
  for (auto* device : devices) device->queue().finish();
  staging_.clear();

  const auto device_ms = [](const compute::event& event) {
    return static_cast<double>(event.duration<std::chrono::nanoseconds>().count()) / 1e6;
  };
  RunReport report;
  const auto on_timeline = [&](const std::string& stage, const std::string& command, std::size_t device,
                               const compute::event& event) {
    const auto at = [&](cl_profiling_info when) {
      return (static_cast<double>(event.get_profiling_info<cl_ulong>(when)) + clock_offsets[device]) / 1e3;
    };
    report.timeline.push_back(
        {stage, command, static_cast<int>(device), at(CL_PROFILING_COMMAND_START), at(CL_PROFILING_COMMAND_END)});
  };
  const auto since_start_us = [&](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::micro>(t - start).count();
  };
  for (std::size_t i = 0; i < stages.size(); ++i) {
    for (const auto& [from, to] : host_spans[i]) {
      report.timeline.push_back({timings[i].name, "host work", TimelineSpan::kHost, since_start_us(from), since_start_us(to)});
    }
    for (std::size_t e = 0; e < events[i].size(); ++e) {
      on_timeline(timings[i].name, labels[i][e], timings[i].device, events[i][e]);
      const double ms = device_ms(events[i][e]);
      timings[i].device_ms += ms;
      timings[i].command_ms[labels[i][e]] += ms;
      ++timings[i].command_count[labels[i][e]];
    }
  }
  for (std::size_t d = 0; d < devices.size(); ++d) {
    if (transfers[d].empty()) continue;
    StageTiming timing;
    timing.name = "transfers to " + devices[d]->device().name();
    timing.device = d;
    for (const auto& [name, on, event] : transfers[d]) {
      on_timeline(timing.name, name, on, event);
      const double ms = device_ms(event);
      timing.device_ms += ms;
      timing.command_ms[name] += ms;
      ++timing.command_count[name];
    }
    report.transfers.push_back(std::move(timing));
  }
  report.stages = std::move(timings);
  report.wall_ms = elapsed_ms(start);
  for (const auto& pool : pools_) report.peak_device_bytes += pool.peak_bytes;
  return report;
}

Executor::Copy& Executor::kept_copy(const std::string& name) {
  const auto found = live_.find(name);
  if (found == live_.end()) throw std::logic_error("buffer '" + name + "' was not kept after the run");
  return found->second.copies.at(found->second.home);
}

void Executor::read(const std::string& name, std::size_t bytes, void* data) {
  const Copy& home = kept_copy(name);
  compute::wait_list waits;
  if (home.ready.get()) waits.insert(home.ready);
  for (const auto& event : home.users) waits.insert(event);
  try {
    placement_.devices()[live_.at(name).home]->queue().enqueue_read_buffer(home.buffer, 0, bytes, data, waits);
  } catch (const compute::opencl_error& error) {
    throw_opencl_error("executor", "clEnqueueReadBuffer(" + name + ")", error.error_code());
  }
}

compute::buffer& Executor::buffer(const std::string& name) { return kept_copy(name).buffer; }

const BufferSpec& Executor::spec(const std::string& name) const { return specs_.at(name); }

std::vector<BufferSpec> Executor::retained() const {
  std::vector<BufferSpec> result;
  for (const auto& [name, buffer] : live_) result.push_back(specs_.at(name));
  return result;
}

}  // namespace pastel
