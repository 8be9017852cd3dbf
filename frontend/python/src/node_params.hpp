#pragma once
// Keyword arguments read against a node-model type's parameter schema, as the model-file
// loader reads a YAML mapping: the same kinds (a number, a list, a list of rows, records), the
// same defaults, and an error naming the parameter for an unknown name or a wrong kind.

#include "bindings.hpp"
#include "nefsim/core/parameters.hpp"

namespace nefsim::python {

/// `object` names the values in errors ("node 'cart'").
ParamValues read_params(const py::dict& kwargs, const std::string& object,
                        const ParamSchema& schema);

}  // namespace nefsim::python
