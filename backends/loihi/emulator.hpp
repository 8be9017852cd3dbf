#pragma once
// The emulators of a mapped model. Emulator is integer-exact, in the update order of
// loihi.md §2 (nengo-loihi emulator/interface.py), bit for bit:
//   1. spikes of the previous step (and host spikes queued then) add their weight rows
//      into the input accumulators q;
//   4. q <- wrap21(q);
//   5. u <- wrap23(floor_decay(u, decay_u, offset 1) + q);
//   6. u2 <- wrap23(u + bias);
//   7. v <- floor_decay(v, decay_v, offset 0) + u2;   8. v <- clip(v, vmin, vmax);
//   9. v <- 0 while refractory;   10. spike when v > vth (strict), then v <- 0;
//  11. the refractory counter is set to refract_delay on a spike, then every counter
//      counts down to 0.
// floor_decay(x, d, o) = sign(x) floor(|x| (4096 - o - d) / 4096), a floor toward zero.
// FloatEmulator runs the same blocks, routes and order on the float model of
// chip_model.hpp, without quantization (exact exponential decays, float weights), so that
// a run's difference between the two is what discretization costs.
// Both run PES on learning synapses (learning.hpp) between steps 1 and 4.
// Both count what costs energy: synaptic events (a delivered spike touching one stored
// weight), active and idle compartment updates, and spike routes by distance.

#include <cstdint>
#include <vector>

#include "learning.hpp"
#include "mapping.hpp"
#include "routes.hpp"

namespace nefsim::loihi {

struct ChipCounters {
  std::uint64_t steps = 0;
  std::uint64_t synaptic_ops = 0;
  std::uint64_t active_updates = 0, idle_updates = 0;  // idle: no input and zero u and v
  std::uint64_t spikes = 0;                            // compartments that fired
  std::uint64_t routes_within_tile = 0;  // spike deliveries to a core of the same tile
  std::uint64_t hops_east_west = 0, hops_north_south = 0;
  std::uint64_t routes_between_chips = 0;
  std::uint64_t host_spikes = 0;  // host -> chip spikes delivered
};

/// What both emulators share: routes, spike lists, host spikes and counters.
class EmulatorBase {
 public:
  EmulatorBase(const Mapping& m, bool integer);
  /// Queues a host spike on host axon 2 value + (0 on, 1 off), delivered at the next step.
  void host_spike(std::size_t axon) { host_pending_.push_back(static_cast<std::uint32_t>(axon)); }
  /// The compartments that fired in the last step, ascending.
  const std::vector<std::uint32_t>& spiked() const { return spiked_; }
  /// The global index of compartment i of block b.
  std::size_t compartment(std::size_t block, std::size_t i) const {
    return routes_.block_base[block] + i;
  }
  std::size_t size() const { return routes_.compartments(); }
  const ChipCounters& counters() const { return counters_; }
  /// The PES errors the next step learns from (ChipModel::error_in_size values).
  void set_errors(const double* errors) { learning_.set_errors(errors); }
  const PesLearning& learning() const { return learning_; }

 protected:
  void begin_step();  // moves the pending host spikes to this step's
  void end_step(std::uint64_t active);

  RouteTable routes_;
  PesLearning learning_;
  std::vector<std::uint32_t> spiked_, spiked_next_, host_pending_, host_now_;
  ChipCounters counters_;
};

class Emulator final : public EmulatorBase {
 public:
  explicit Emulator(const Mapping& m);
  /// One chip step. Allocation-free.
  void step();
  std::int32_t voltage(std::size_t c) const { return v_[c]; }
  std::int32_t current(std::size_t c) const { return u_[c]; }
  /// The voltage in float units (threshold 1 for a neuron).
  double voltage_value(std::size_t c) const { return v_[c] / v_scale_[c]; }
  /// Learning synapse k's learned matrix (dims x pre neurons, row-major), decoder units.
  void learned(std::size_t k, double* out) const { learning_.learned(k, weights_.data(), out); }

 private:
  struct PieceParams {
    std::uint32_t begin, end;
    std::int64_t retain_u, retain_v;  // 4096 - offset - decay
    std::int32_t vth, vmin, vmax, refract_delay;
  };
  std::vector<PieceParams> pieces_;
  std::vector<std::int32_t> weights_;  // the pool of routes_
  std::vector<std::int32_t> u_, v_, bias_, refract_;
  std::vector<std::int64_t> q_;
  std::vector<double> v_scale_;
};

class FloatEmulator final : public EmulatorBase {
 public:
  explicit FloatEmulator(const Mapping& m);
  void step();
  double voltage_value(std::size_t c) const { return v_[c]; }
  void learned(std::size_t k, double* out) const { learning_.learned(k, weights_.data(), out); }

 private:
  struct PieceParams {
    std::uint32_t begin, end;
    double retain_u, gain_u, retain_v, gain_v, vth;
    std::int32_t refract_delay;
  };
  std::vector<PieceParams> pieces_;
  std::vector<double> weights_, u_, v_, bias_, q_;
  std::vector<std::int32_t> refract_;
};

}  // namespace nefsim::loihi
