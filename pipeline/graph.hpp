#pragma once
#include <algorithm>
#include <any>
#include <boost/compute/buffer.hpp>
#include <boost/compute/event.hpp>
#include <boost/compute/kernel.hpp>
#include <boost/compute/utility/wait_list.hpp>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "host/device.hpp"
#include "pipeline/board_keys.hpp"
#include "pipeline/placement.hpp"

namespace pastel {
namespace compute = boost::compute;

// How `--dump-stages` pictures a buffer.
enum class View { None, Gray, Rgba, Flow, Labels, Mask, Layers };

struct BufferSpec {
  std::string name;
  std::size_t bytes = 0;
  View view = View::None;
  int width = 0;
  int height = 0;
  int planes = 1;  // layered buffers hold `planes` images one after another
};

using ParameterList = std::vector<std::pair<std::string, std::string>>;

// Host-side values one stage hands to later ones (board_keys.hpp): counts that decide the size of later
// buffers, the region table, and the host copies of results host stages work on (the labels); never a
// device buffer.
class Blackboard {
 public:
  template <class T>
  void put(const BoardKey<T>& key, T value) {
    values_[key.name] = std::move(value);
  }
  template <class T>
  const T& get(const BoardKey<T>& key) const {
    const auto found = values_.find(key.name);
    if (found == values_.end()) throw std::logic_error(std::string("blackboard has no '") + key.name + "'");
    return std::any_cast<const T&>(found->second);
  }

 private:
  std::map<std::string, std::any> values_;
};

class StageContext;

// A stage declares what it reads and writes by name; it knows nothing of files or the command line.
class Stage {
 public:
  Stage(std::string name, std::vector<std::string> inputs, std::vector<std::string> outputs)
      : name_(std::move(name)), inputs_(std::move(inputs)), outputs_(std::move(outputs)) {}
  virtual ~Stage() = default;
  const std::string& name() const { return name_; }
  const std::vector<std::string>& inputs() const { return inputs_; }
  const std::vector<std::string>& outputs() const { return outputs_; }
  // The blackboard entries the stage gets (in specs or run) and puts.
  const std::vector<std::string>& board_inputs() const { return board_inputs_; }
  const std::vector<std::string>& board_outputs() const { return board_outputs_; }
  // One spec per output, asked just before the stage runs: sizes may depend on what earlier stages put on
  // the blackboard (how many regions, how many darts).
  virtual std::vector<BufferSpec> specs(const Blackboard& board) const = 0;
  virtual ParameterList parameters() const { return {}; }
  // The programs the stage's kernels come from, as far as they are known before it runs (one whose options
  // followed from the data would be left out: what the data decides is a kernel argument instead): a start
  // with empty caches builds them ahead, in another process (`pastel build-programs`).
  virtual std::vector<ProgramKey> programs() const { return {}; }
  virtual void run(StageContext& context) = 0;
  // Seconds the stage takes on the reference device (PoCL on 2 x86 cores), from its measured cost per
  // sample: long renders are announced before they start. Stages whose cost no option raises return 0
  // (estimate_render counts them per pixel).
  virtual double reference_seconds() const { return 0.0; }
  // Where the default placement puts the stage.
  virtual Affinity affinity() const { return Affinity::Device; }
  // Inputs the stage waits for on the host (through events it was handed on the blackboard) rather than
  // reading them with device commands: they order the stage and keep the buffer alive, but are not copied
  // to the stage's device.
  bool holds_only(const std::string& input) const {
    return std::find(held_.begin(), held_.end(), input) != held_.end();
  }

 protected:
  // For stages whose outputs are only known as they are configured (the tests' host buffers).
  void add_output(const std::string& name) { outputs_.push_back(name); }
  void hold_only(const std::string& input) { held_.push_back(input); }
  template <class T>
  void reads(const BoardKey<T>& key) {
    board_inputs_.push_back(key.name);
  }
  template <class T>
  void writes(const BoardKey<T>& key) {
    board_outputs_.push_back(key.name);
  }

 private:
  std::string name_;
  std::vector<std::string> inputs_;
  std::vector<std::string> outputs_;
  std::vector<std::string> held_;
  std::vector<std::string> board_inputs_;
  std::vector<std::string> board_outputs_;
};

// Everything a stage enqueues goes through its context, which orders it: the stage's first command waits
// for the producers of its inputs and for the last users of any recycled buffer it writes, each later one
// for the one before. No command relies on the queue being in order.
class StageContext {
 public:
  StageContext(Runtime& runtime, Blackboard& board, const Stage& stage, std::map<std::string, compute::buffer*> buffers,
               std::vector<compute::event> wait_for)
      : runtime_(runtime),
        board_(board),
        declared_(stage),
        stage_(stage.name()),
        buffers_(std::move(buffers)),
        wait_for_(std::move(wait_for)) {}

  compute::buffer& buffer(const std::string& name);
  // A small read-only table (weights) in the stage's device memory, written before the stage's next command;
  // it lives as long as a kernel holds it.
  compute::buffer table(const void* data, std::size_t bytes);
  // The blackboard, for the entries the stage declared.
  template <class T>
  const T& get(const BoardKey<T>& key) const {
    require_declared(declared_.board_inputs(), key.name, "get");
    return board_.get(key);
  }
  template <class T>
  void put(const BoardKey<T>& key, T value) {
    require_declared(declared_.board_outputs(), key.name, "put");
    board_.put(key, std::move(value));
  }
  const std::string& stage() const { return stage_; }

  compute::kernel kernel(const std::string& file, const std::string& name, const std::string& options = "");
  compute::kernel kernel(const ProgramKey& program, const std::string& name) {
    return kernel(program.file, name, program.options);
  }
  // Enqueues a 1-D or 2-D range; its device time is recorded. The global size is rounded up to a multiple of
  // the local one (kernels check their bounds); a local size of 0 takes the device's fixed default (graph.cpp:
  // kCpuLocalSizes, kGpuLocalSizes), never the driver's choice: PoCL compiles a kernel once per local size,
  // and a size it picked from the global one compiled every kernel again for each new image size.
  void launch(const compute::kernel& kernel, std::size_t global_x, std::size_t global_y = 0, std::size_t local_x = 0,
              std::size_t local_y = 0);
  // Transfers, timed as "transfers". write and read return when the host memory may be reused or read.
  void write(compute::buffer& buffer, std::size_t offset, std::size_t bytes, const void* data);
  void read(compute::buffer& buffer, std::size_t offset, std::size_t bytes, void* data);
  // Returns at once; the event says when `data` holds the bytes (a later stage may wait on it).
  compute::event read_async(compute::buffer& buffer, std::size_t offset, std::size_t bytes, void* data);
  void fill(compute::buffer& buffer, const void* pattern, std::size_t pattern_bytes, std::size_t offset, std::size_t bytes);
  void copy(compute::buffer& from, compute::buffer& to, std::size_t from_offset, std::size_t to_offset, std::size_t bytes);
  // The buffer's bytes for the host to read, once what the stage enqueued before is done, until the stage
  // ends: on a CPU device the buffer's own memory (the 20 MB the region statistics read were copied into
  // fresh host pages, 10 ms of an idle device a render).
  const void* map_read(compute::buffer& buffer, std::size_t offset, std::size_t bytes);
  // Gives back every mapping; the executor calls it when the stage has run.
  void unmap_all();
  ~StageContext();
  StageContext(const StageContext&) = delete;
  StageContext& operator=(const StageContext&) = delete;
  // Times work the stage does on the host (union-find, the dart set), counted in the stage's time.
  void host_work(const std::function<void()>& work);

  using HostSpan = std::pair<std::chrono::steady_clock::time_point, std::chrono::steady_clock::time_point>;
  const std::vector<compute::event>& events() const { return events_; }
  const std::vector<std::string>& labels() const { return labels_; }
  double host_ms() const { return host_ms_; }
  const std::vector<HostSpan>& host_spans() const { return host_spans_; }

 private:
  void require_declared(const std::vector<std::string>& declared, const char* key, const char* access) const;
  // What the next command waits for: the stage's previous command, or before the first the stage's inputs.
  compute::wait_list next_waits() const;
  void record(const compute::event& event, const std::string& label);
  // Enqueues a transfer after next_waits(), records it, and names the stage and `call` if it fails.
  template <class Enqueue>
  void transfer(const char* call, const Enqueue& enqueue);

  Runtime& runtime_;
  Blackboard& board_;
  const Stage& declared_;
  std::string stage_;
  std::map<std::string, compute::buffer*> buffers_;
  std::vector<compute::event> wait_for_;
  std::vector<compute::event> events_;
  std::vector<std::string> labels_;
  double host_ms_ = 0.0;
  std::vector<HostSpan> host_spans_;
  std::vector<std::pair<compute::buffer, void*>> mapped_;
};

class Graph {
 public:
  Stage& add(std::unique_ptr<Stage> stage);
  template <class S, class... Args>
  S& emplace(Args&&... args) {
    return static_cast<S&>(add(std::make_unique<S>(std::forward<Args>(args)...)));
  }
  // Buffers the caller reads after the run; everything else is recycled once its last reader is done.
  void keep(const std::string& buffer) { kept_.push_back(buffer); }

  const std::vector<std::unique_ptr<Stage>>& stages() const { return stages_; }
  const std::vector<std::string>& kept() const { return kept_; }
  // The stages' reference_seconds, summed, and the stage that takes the most of them.
  std::pair<double, const Stage*> reference_seconds() const;
  // The stages' programs, each once, in the order the stages first need them.
  std::vector<ProgramKey> programs() const;

 private:
  std::vector<std::unique_ptr<Stage>> stages_;
  std::vector<std::string> kept_;
};

struct StageTiming {
  std::string name;
  std::size_t device = 0;  // its position in the placement's devices
  double device_ms = 0.0;  // summed OpenCL profiling times of the stage's commands
  double host_ms = 0.0;    // host work the stage declared
  std::map<std::string, double> command_ms;  // device_ms by kernel ("transfers" for reads, writes, fills)
  std::map<std::string, int> command_count;  // how many of each
  double ms() const { return device_ms + host_ms; }
};

// One command, or one piece of a stage's host work, on the run's timeline.
struct TimelineSpan {
  static constexpr int kHost = -1;
  std::string stage, command;
  int lane = kHost;  // the device's position in the placement, or kHost
  double start_us = 0.0, end_us = 0.0;  // since the run began (device clocks aligned to the host's)
};

struct RunReport {
  std::vector<StageTiming> stages;
  // The copies between devices the executor inserted, one entry per destination device ("transfers to
  // DEVICE"), its command_ms by buffer; empty when every stage ran on one device.
  std::vector<StageTiming> transfers;
  std::vector<TimelineSpan> timeline;
  double wall_ms = 0.0;
  std::size_t peak_device_bytes = 0;  // summed over the devices
};

// Orders the graph, places each stage on its device, allocates device buffers by lifetime (a freed buffer is
// reused by a later one that fits), chains each stage after its producers with events, copies a buffer to
// another device when a stage there reads it, and records every stage's time.
class Executor {
 public:
  explicit Executor(Runtime& runtime) : Executor(Placement(runtime)) {}
  explicit Executor(Placement placement);

  // Keep every buffer alive after the run, for --dump-stages and the tests.
  void keep_everything(bool keep) { keep_everything_ = keep; }

  RunReport run(Graph& graph);

  const Placement& placement() const { return placement_; }
  const Blackboard& board() const { return board_; }
  // A kept buffer, on the device of the stage that wrote it.
  compute::buffer& buffer(const std::string& name);
  // Blocking read of a kept buffer, after every command that used it.
  void read(const std::string& name, std::size_t bytes, void* data);
  template <class T>
  std::vector<T> read(const std::string& name, std::size_t count) {
    std::vector<T> values(count);
    if (count > 0) read(name, count * sizeof(T), values.data());
    return values;
  }
  const BufferSpec& spec(const std::string& name) const;
  std::vector<BufferSpec> retained() const;

 private:
  // A freed buffer and the last commands that used it: whoever reuses it waits for those, so a writer never
  // overwrites what a reader still reads.
  struct Pooled {
    compute::buffer buffer;
    std::vector<compute::event> users;
  };
  // One device's copy of a buffer: the command after which it holds the data there, and the last commands
  // of the stages (and transfers) that used it there since.
  struct Copy {
    compute::buffer buffer;
    compute::event ready;
    std::vector<compute::event> users;
  };
  struct Live {
    std::size_t home = 0;  // the device of the stage that wrote it
    std::map<std::size_t, Copy> copies;
  };
  struct DevicePool {
    std::multimap<std::size_t, Pooled> free;
    std::size_t allocated_bytes = 0;
    std::size_t peak_bytes = 0;
  };
  std::vector<Stage*> order(const Graph& graph) const;
  // Per device, what turns its profiling clock into nanoseconds since `start` on the host's.
  std::vector<double> device_clock_offsets(std::chrono::steady_clock::time_point start);
  Pooled acquire(std::size_t device, std::size_t bytes, const std::string& name);
  // The buffer's copy on `device`, made (through host memory) if the stage that wrote it ran elsewhere.
  // The transfer's read (on the buffer's home device) and write, under the buffer's name.
  struct TransferCommand {
    std::string buffer;
    std::size_t device;
    compute::event event;
  };
  using TransferLog = std::vector<TransferCommand>;
  Copy& copy_on(std::size_t device, const std::string& name, TransferLog& log);
  void release(const std::string& name);
  // A kept buffer's copy on the device that wrote it; throws std::logic_error if it was not kept.
  Copy& kept_copy(const std::string& name);

  Placement placement_;
  bool keep_everything_ = false;
  Blackboard board_;
  std::map<std::string, Live> live_;
  std::map<std::string, BufferSpec> specs_;
  std::vector<DevicePool> pools_;
  // Host memory a transfer passes through, held until the run has finished.
  std::vector<std::shared_ptr<std::vector<unsigned char>>> staging_;
};

}  // namespace pastel
