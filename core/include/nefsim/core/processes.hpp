#pragma once
// Nengo's processes as node models: signals whose values depend on the run's step (and, for
// the random ones, on a seed). The models made here only describe the signal; the builder runs
// the copy NodeModel::for_run makes with the step and the node's seed, whose output is then a
// function of the step alone (run to run, after a reset, and for every clone).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "nefsim/core/node_model.hpp"

namespace nefsim {

/// Nengo's WhiteNoise(dist=Gaussian(mean, stddev), scale): each step a fresh vector of `size`
/// Gaussian values, all times 1 / sqrt(dt) when `scale` (so that its integral's variance
/// grows as stddev^2 t whatever the step). `seed`, when given, replaces the node's derived seed.
NodeModelPtr white_noise_node(std::size_t size, double mean = 0.0, double stddev = 1.0,
                              bool scale = true, std::optional<std::uint64_t> seed = {});

/// Nengo's WhiteSignal(period, high, rms, y0): `size` independent signals of random Fourier
/// coefficients with equal power below `high` Hz and none above, periodic in `period` (rounded
/// to an even number of steps), with root mean square `rms`; with `y0`, each starts where it is
/// closest to y0. Needs high >= 1 / period, and at run time high <= 0.5 / dt (Nyquist).
NodeModelPtr white_signal_node(std::size_t size, double period, double high, double rms = 0.5,
                               std::optional<double> y0 = {},
                               std::optional<std::uint64_t> seed = {});

/// How Piecewise goes between its times: `zero` holds each value from its time on (zeros
/// before the first), `linear` interpolates between them (zeros outside the first and last).
enum class Interpolation { zero, linear };

/// Nengo's Piecewise(data, interpolation): `data` maps times to values of one size (in any
/// order; times distinct). `linear` needs at least two times.
NodeModelPtr piecewise_node(std::vector<std::pair<double, Eigen::VectorXd>> data,
                            Interpolation interpolation = Interpolation::zero);

/// Nengo's PresentInput(inputs, presentation_time): each input in turn for presentation_time
/// seconds, cycling through them.
NodeModelPtr present_input_node(std::vector<Eigen::VectorXd> inputs, double presentation_time);

}  // namespace nefsim
