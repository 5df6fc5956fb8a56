#include "pipeline/graph.hpp"

#include <algorithm>
#include <boost/compute/exception/opencl_error.hpp>
#include <chrono>
#include <set>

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

void StageContext::launch(const compute::kernel& kernel, std::size_t global_x, std::size_t global_y, std::size_t local_x,
                          std::size_t local_y) {
  if (global_x == 0) return;
  const auto round_up = [](std::size_t n, std::size_t m) { return m == 0 ? n : (n + m - 1) / m * m; };
  const std::size_t local[2] = {local_x, local_y == 0 ? 1 : local_y};
  const std::size_t global[2] = {round_up(global_x, local_x), round_up(global_y == 0 ? 1 : global_y, local[1])};
  const cl_uint dims = global_y == 0 ? 1 : 2;
  const std::size_t* local_size = local_x == 0 ? nullptr : local;
  const auto waits = next_waits();
  cl_event raw = nullptr;
  const cl_int status = clEnqueueNDRangeKernel(runtime_.queue().get(), kernel.get(), dims, nullptr, global, local_size,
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

void StageContext::host_work(const std::function<void()>& work) {
  const auto start = std::chrono::steady_clock::now();
  work();
  host_ms_ += elapsed_ms(start);
}

Stage& Graph::add(std::unique_ptr<Stage> stage) {
  stages_.push_back(std::move(stage));
  return *stages_.back();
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
  std::map<std::string, std::size_t> producer;
  for (std::size_t i = 0; i < stages.size(); ++i) {
    for (const auto& name : stages[i]->outputs()) {
      if (!producer.emplace(name, i).second) throw std::logic_error("two stages write buffer '" + name + "'");
    }
  }
  std::vector<std::set<std::size_t>> needs(stages.size());
  for (std::size_t i = 0; i < stages.size(); ++i) {
    for (const auto& name : stages[i]->inputs()) {
      const auto found = producer.find(name);
      if (found == producer.end()) {
        throw std::logic_error("stage '" + stages[i]->name() + "' reads '" + name + "' that no stage writes");
      }
      needs[i].insert(found->second);
    }
  }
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

Executor::Pooled Executor::acquire(std::size_t bytes, const std::string& name) {
  bytes = std::max<std::size_t>(bytes, 4);
  // Best fit among freed buffers, but never waste more than half of one.
  const auto found = pool_.lower_bound(bytes);
  if (found != pool_.end() && found->first <= 2 * bytes) {
    Pooled reused = found->second;
    pool_.erase(found);
    return reused;
  }
  const auto& device = runtime_.device();
  if (bytes > device.get_info<cl_ulong>(CL_DEVICE_MAX_MEM_ALLOC_SIZE) ||
      allocated_bytes_ + bytes > runtime_.memory_limit()) {
    throw Error("the image needs more memory than device '" + device.name() + "' can hold (buffer '" + name +
                "' of " + std::to_string(bytes >> 20) + " MiB on top of " + std::to_string(allocated_bytes_ >> 20) +
                " MiB, limit " + std::to_string(runtime_.memory_limit() >> 20) + " MiB); try a smaller image");
  }
  try {
    compute::buffer created(runtime_.context(), bytes);
    allocated_bytes_ += bytes;
    peak_bytes_ = std::max(peak_bytes_, allocated_bytes_);
    return {created, {}};
  } catch (const compute::opencl_error& error) {
    throw_opencl_error("executor", "clCreateBuffer(" + name + ")", error.error_code());
  }
}

void Executor::release(const std::string& name) {
  const auto found = live_.find(name);
  if (found == live_.end()) return;
  pool_.emplace(found->second.size(), Pooled{found->second, std::move(users_[name])});
  users_.erase(name);
  live_.erase(found);
}

RunReport Executor::run(Graph& graph) {
  const auto start = std::chrono::steady_clock::now();
  const auto stages = order(graph);

  std::map<std::string, std::size_t> last_use;
  std::map<std::string, std::size_t> produced_by;
  for (std::size_t i = 0; i < stages.size(); ++i) {
    for (const auto& name : stages[i]->outputs()) {
      produced_by[name] = i;
      last_use[name] = i;
    }
    for (const auto& name : stages[i]->inputs()) last_use[name] = i;
  }
  const std::set<std::string> kept(graph.kept().begin(), graph.kept().end());

  std::vector<std::vector<compute::event>> events(stages.size());
  std::vector<StageTiming> timings(stages.size());
  std::vector<std::vector<std::string>> labels(stages.size());
  for (std::size_t i = 0; i < stages.size(); ++i) {
    Stage& stage = *stages[i];
    std::map<std::string, compute::buffer*> buffers;
    std::vector<compute::event> wait_for;
    for (const auto& name : stage.inputs()) {
      buffers[name] = &live_.at(name);
      const auto& producer_events = events[produced_by.at(name)];
      if (!producer_events.empty()) wait_for.push_back(producer_events.back());
    }
    for (const auto& spec : stage.specs(board_)) {
      specs_[spec.name] = spec;
      auto pooled = acquire(spec.bytes, spec.name);
      wait_for.insert(wait_for.end(), pooled.users.begin(), pooled.users.end());
      live_.erase(spec.name);
      users_[spec.name].clear();
      live_.emplace(spec.name, pooled.buffer);
      buffers[spec.name] = &live_.at(spec.name);
    }
    StageContext context(runtime_, board_, stage.name(), std::move(buffers), std::move(wait_for));
    try {
      stage.run(context);
    } catch (const compute::opencl_error& error) {
      throw_opencl_error(stage.name(), "an OpenCL call", error.error_code());
    }
    events[i] = context.events();
    labels[i] = context.labels();
    if (!events[i].empty()) {
      for (const auto* names : {&stage.inputs(), &stage.outputs()})
        for (const auto& name : *names) users_[name].push_back(events[i].back());
    }
    timings[i].name = stage.name();
    timings[i].host_ms = context.host_ms();

    if (keep_everything_) continue;
    for (const auto& [name, last] : last_use) {
      if (last == i && !kept.count(name)) release(name);
    }
  }
  runtime_.queue().finish();

  RunReport report;
  for (std::size_t i = 0; i < stages.size(); ++i) {
    for (std::size_t e = 0; e < events[i].size(); ++e) {
      const double ms = static_cast<double>(events[i][e].duration<std::chrono::nanoseconds>().count()) / 1e6;
      timings[i].device_ms += ms;
      timings[i].command_ms[labels[i][e]] += ms;
      ++timings[i].command_count[labels[i][e]];
    }
  }
  report.stages = std::move(timings);
  report.wall_ms = elapsed_ms(start);
  report.peak_device_bytes = peak_bytes_;
  return report;
}

void Executor::read(const std::string& name, std::size_t bytes, void* data) {
  compute::wait_list waits;
  for (const auto& event : users_[name]) waits.insert(event);
  try {
    runtime_.queue().enqueue_read_buffer(buffer(name), 0, bytes, data, waits);
  } catch (const compute::opencl_error& error) {
    throw_opencl_error("executor", "clEnqueueReadBuffer(" + name + ")", error.error_code());
  }
}

compute::buffer& Executor::buffer(const std::string& name) {
  const auto found = live_.find(name);
  if (found == live_.end()) throw std::logic_error("buffer '" + name + "' was not kept after the run");
  return found->second;
}

const BufferSpec& Executor::spec(const std::string& name) const { return specs_.at(name); }

std::vector<BufferSpec> Executor::retained() const {
  std::vector<BufferSpec> result;
  for (const auto& [name, buffer] : live_) result.push_back(specs_.at(name));
  return result;
}

}  // namespace pastel
