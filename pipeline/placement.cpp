#include "pipeline/placement.hpp"

#include <stdexcept>

#include "pipeline/graph.hpp"

namespace pastel {

namespace {
bool is_gpu(const Runtime& runtime) { return (runtime.device().type() & CL_DEVICE_TYPE_GPU) != 0; }
bool is_cpu(const Runtime& runtime) { return (runtime.device().type() & CL_DEVICE_TYPE_CPU) != 0; }

double throughput(const Runtime& runtime) {
  const auto& device = runtime.device();
  return static_cast<double>(device.compute_units()) * static_cast<double>(device.clock_frequency());
}
}  // namespace

Placement::Placement(std::vector<Runtime*> devices) : devices_(std::move(devices)) {
  if (devices_.empty()) throw std::logic_error("a placement needs at least one device");
  for (std::size_t i = 1; i < devices_.size(); ++i) {
    const Runtime& best = *devices_[fastest_];
    const Runtime& candidate = *devices_[i];
    if (is_gpu(candidate) != is_gpu(best) ? is_gpu(candidate) : throughput(candidate) > throughput(best)) fastest_ = i;
  }
  beside_host_ = fastest_;
  for (std::size_t i = 0; i < devices_.size(); ++i) {
    if (i != fastest_ && is_cpu(*devices_[i])) {
      beside_host_ = i;
      break;
    }
  }
}

void Placement::place(const std::string& stage, std::size_t device) {
  if (device >= devices_.size()) throw std::logic_error("stage '" + stage + "' placed on a device not in the list");
  overrides_[stage] = device;
}

std::size_t Placement::device_for(const Stage& stage) const {
  const auto found = overrides_.find(stage_name(stage));
  if (found != overrides_.end()) return found->second;
  return stage.affinity() == Affinity::Host ? beside_host_ : fastest_;
}

Placement Placement::with_stage_prefix(const std::string& prefix) const {
  Placement prefixed = *this;
  prefixed.stage_prefix_ = prefix;
  return prefixed;
}

std::string Placement::stage_name(const Stage& stage) const { return stage_prefix_ + stage.name(); }

}  // namespace pastel
