#pragma once
// Rate coding of values into spike trains, the input stage of the paper's few-neuron
// controllers: each input value x becomes a train of rate * |x| spikes per second, each spike
// an impulse of amplitude sign(x) / dt (unit area, like a neuron's spike). The train is
// regular, not random: a spike whenever the integral of rate * x passes another integer (a
// sigma-delta modulator), so the count over any interval equals the integral to within one
// spike and a sign change cancels the partial count first. A step may hold several spikes.

#include <cstddef>

#include "nefsim/core/node_model_registry.hpp"

namespace nefsim::models {

/// Throws ValidationError unless size >= 1 and rate > 0 (Hz per unit of input).
NodeModelPtr spike_encoder_node(std::size_t size, double rate);
NodeModelType spike_encoder_node_type();

}  // namespace nefsim::models
