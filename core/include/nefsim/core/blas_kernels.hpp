#pragma once
// Which OpenBLAS kernels the decoder solves run. nefsim chooses them from the CPU when it
// loads OpenBLAS, so that a decoder's bits do not depend on the environment; a program that
// loaded OpenBLAS first (Python's NumPy does, at import) made that choice instead, and its
// decoders can differ from the nefsim executable's in the last bits.

#include <string>

namespace nefsim {

/// The kernels in use ("Haswell", "SkylakeX"), loading OpenBLAS if nothing has yet.
std::string blas_kernels();
/// Whether they are the ones nefsim chooses on this CPU, as the nefsim executable runs them.
bool blas_kernels_chosen();

}  // namespace nefsim
