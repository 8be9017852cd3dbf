#pragma once
// The integer emulator: one chip step in the update order of loihi.md §2 (nengo-loihi
// emulator/interface.py), bit for bit:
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
// It counts what costs energy: synaptic events (a delivered spike touching one stored
// weight), active and idle compartment updates, and spike routes by distance.

#include <cstdint>
#include <vector>

#include "mapping.hpp"

namespace nefsim::loihi {

struct ChipCounters {
  std::uint64_t steps = 0;
  std::uint64_t synaptic_ops = 0;
  std::uint64_t active_updates = 0, idle_updates = 0;  // idle: no input and zero u and v
  std::uint64_t spikes = 0;                             // compartments that fired
  std::uint64_t routes_within_tile = 0;                 // spike deliveries to a core of the same tile
  std::uint64_t hops_east_west = 0, hops_north_south = 0;
  std::uint64_t routes_between_chips = 0;
  std::uint64_t host_spikes = 0;                        // host -> chip spikes delivered
};

class Emulator {
 public:
  explicit Emulator(const Mapping& m);
  /// Queues a host spike on host axon 2 value + (0 on, 1 off), delivered at the next step.
  void host_spike(std::size_t axon) { host_pending_.push_back(static_cast<std::uint32_t>(axon)); }
  /// One chip step. Allocation-free.
  void step();
  /// The compartments that fired in the last step, ascending.
  const std::vector<std::uint32_t>& spiked() const { return spiked_; }
  std::int32_t voltage(std::size_t c) const { return v_[c]; }
  std::int32_t current(std::size_t c) const { return u_[c]; }
  /// The global index of compartment i of block b.
  std::size_t compartment(std::size_t block, std::size_t i) const { return block_base_[block] + i; }
  /// Integer V per float v of a compartment's piece.
  double v_scale(std::size_t c) const { return v_scale_[c]; }
  std::size_t size() const { return u_.size(); }
  const ChipCounters& counters() const { return counters_; }

 private:
  struct Route {
    std::uint32_t q_start, count, weights;  // target compartments and their weight row
    std::uint16_t hops_ew, hops_ns;
    std::uint8_t kind;                      // 0 within tile, 1 across the mesh, 2 between chips
  };
  struct PieceParams {
    std::uint32_t begin, end;
    std::int64_t retain_u, retain_v;        // 4096 - offset - decay
    std::int32_t vth, vmin, vmax, refract_delay;
  };
  void add_routes(const Mapping& m, std::vector<std::vector<Route>>& out, std::size_t block,
                  std::size_t synapse, std::size_t row, std::size_t source_core, std::size_t source_slot);

  std::vector<std::size_t> block_base_;
  std::vector<PieceParams> pieces_;
  std::vector<std::int32_t> weights_;       // every piece's synapse rows
  std::vector<std::vector<std::size_t>> synapse_offset_;  // per piece and synapse, into weights_
  std::vector<Route> routes_;
  std::vector<std::uint32_t> route_start_;  // per compartment, and one past the end
  std::vector<Route> host_routes_;
  std::vector<std::uint32_t> host_route_start_;
  std::vector<std::int32_t> u_, v_, bias_, refract_;
  std::vector<std::int64_t> q_;
  std::vector<double> v_scale_;
  std::vector<std::uint32_t> spiked_, spiked_next_, host_pending_, host_now_;
  ChipCounters counters_;
};

}  // namespace nefsim::loihi
