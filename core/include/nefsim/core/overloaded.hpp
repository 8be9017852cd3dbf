#pragma once
// The usual visitor of lambdas for std::visit: one lambda per alternative of a variant, so that
// a consumer of the built model's records dispatches on their kind in one place.

namespace nefsim {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace nefsim
