#pragma once
// Readers of Nengo's processes in the model-file schema (core/processes.hpp): the node output
// forms {white_noise|white_signal|piecewise|present_input: {...}}, which are also the forms of
// an ensemble's `noise`. Each fails with a ModelFileError at the offending field; the forms
// are documented in docs/model-files.md.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "nefsim/core/node_model.hpp"
#include "yaml_values.hpp"

namespace nefsim::frontend::yaml {

/// The process forms' keys: white_noise, white_signal, piecewise, present_input.
const std::vector<std::string>& process_kinds();

/// The process `kind` with its fields `arg`. `implied_size` is the size where the context
/// fixes it (an ensemble's noise: one value per neuron): the default of white_noise's and
/// white_signal's `size`, which must then be it when given. Otherwise their size defaults to 1.
NodeModelPtr read_process(const std::string& kind, const Value& arg,
                          std::optional<std::size_t> implied_size = std::nullopt);

/// {kind: {...}} with kind one of process_kinds(), read by read_process.
NodeModelPtr read_process(const Value& v, std::optional<std::size_t> implied_size);

}  // namespace nefsim::frontend::yaml
