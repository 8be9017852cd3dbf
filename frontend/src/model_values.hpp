#pragma once
// Readers of the model-file schema's value types: distributions, synapses, solvers, neuron
// types, named functions, transforms and endpoint slices. Each fails with a ModelFileError at
// the offending node. The accepted forms are documented in docs/model-files.md.

#include <string>

#include "nefsim/core/distributions.hpp"
#include "nefsim/core/neuron_types.hpp"
#include "nefsim/core/solvers.hpp"
#include "nefsim/core/synapse.hpp"
#include "nefsim/core/value_function.hpp"
#include "nefsim/frontend/network.hpp"
#include "yaml_values.hpp"

namespace nefsim::frontend::yaml {

/// {uniform: [low, high]}, {gaussian: ...}, {choice: ...}, {linspace: ...},
/// {uniform_hypersphere: {surface: bool}}, or explicit values: a number (one value for every
/// row), a list of numbers (n x 1) or a list of lists (n x d).
DistributionPtr read_distribution(const Value& v);
/// A number (Lowpass(tau)), none or null, {lowpass: tau}, {alpha: tau}, {triangle: t} or
/// {linear_filter: {num: [...], den: [...], analog: true}}.
Synapse read_synapse(const Value& v);
/// A solver name, or {name: {parameter: value, ...}}.
SolverPtr read_solver(const Value& v);
/// A neuron type name, or {type: name, parameter: value, ...}.
NeuronTypePtr read_neuron(const Value& v);
/// One of the named functions of value_function.hpp, {zero: n} (n zeros) or {expr: ...}.
ValueFunction read_function(const Value& v);
/// A number (scalar), a list (diagonal), a list of rows (post x pre) or {sparse: ...}.
/// A number, a list (diagonal), a list of rows or {sparse: ...}; a sparse side may be no longer
/// than `largest`, the size of the model's largest object.
Transform read_transform(const Value& v, std::size_t largest);
/// The index part of an endpoint string, `text` such as "", "[1]", "[0, 2]", "[0:4]" or
/// "[0:8:2]"; failures are reported at v, the whole endpoint string.
Slice read_slice(const Value& v, const std::string& text);

}  // namespace nefsim::frontend::yaml
