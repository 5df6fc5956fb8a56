#pragma once
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "host/device.hpp"

namespace pastel {

class Stage;

// Where a stage's work is: on a device (per-pixel kernels), or mostly on the host (union-find, region
// statistics, the dart set, the pencil search), which reads its inputs back and uploads its results.
enum class Affinity { Device, Host };

// Which device runs each stage. The default puts device stages on the fastest device (a GPU before a CPU,
// then the most compute units x clock) and host stages on a CPU device other than that one when there is
// one (its transfers are copies in host memory, and it works while the fastest device runs the per-pixel
// branches); `place` overrides a stage by name. A graph run as a step of another (the automatic strokes'
// analysis) takes a copy whose stage names carry a prefix, so that its stages are placed and reported apart.
class Placement {
 public:
  explicit Placement(std::vector<Runtime*> devices);
  // Everything on one device.
  Placement(Runtime& runtime) : Placement(std::vector<Runtime*>{&runtime}) {}  // NOLINT(google-explicit-constructor)

  void place(const std::string& stage, std::size_t device);
  std::size_t device_for(const Stage& stage) const;
  Placement with_stage_prefix(const std::string& prefix) const;
  // The name `stage` is placed and reported under: its own, after the prefix.
  std::string stage_name(const Stage& stage) const;

  const std::vector<Runtime*>& devices() const { return devices_; }
  const std::map<std::string, std::size_t>& overrides() const { return overrides_; }
  std::size_t fastest() const { return fastest_; }
  std::size_t beside_host() const { return beside_host_; }

 private:
  std::vector<Runtime*> devices_;
  std::map<std::string, std::size_t> overrides_;
  std::size_t fastest_ = 0;
  std::size_t beside_host_ = 0;
  std::string stage_prefix_;
};

}  // namespace pastel
