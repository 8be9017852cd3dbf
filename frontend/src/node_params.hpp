#pragma once
// Reads the parameters of a node-model type (plants, controllers) from YAML against the
// type's schema, and puts the errors its factory raises back on the offending field.

#include <string>

#include "nefsim/core/parameters.hpp"
#include "yaml_values.hpp"

namespace nefsim::frontend::yaml {

/// The keys of mapping v read by `schema` (plus any keys in `also_allowed`, such as "type"); an
/// absent key reads as its default. Unknown keys, wrong kinds and missing required keys fail
/// at their field.
ParamValues read_params(const Value& v, const std::string& object, const ParamSchema& schema,
                        const std::vector<std::string>& also_allowed = {});

/// Runs f (a factory reading values from mapping v) and turns a ValidationError whose attribute
/// is a parameter path ("links[1].mass", "Q") into a ModelFileError at that field of v, or at v.
template <class F>
auto with_params_located(const Value& v, F&& f) -> decltype(f());

/// The value at `path` ("links[1].mass") inside mapping v, or v when there is none.
Value locate(const Value& v, const std::string& path);

template <class F>
auto with_params_located(const Value& v, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const ModelFileError&) {
    throw;
  } catch (const ValidationError& e) {
    const Value at = locate(v, e.attr());
    if (at.path != v.path) at.fail(e.message());
    v.fail(e.what());
  } catch (const Error& e) {
    v.fail(e.what());
  }
}

}  // namespace nefsim::frontend::yaml
