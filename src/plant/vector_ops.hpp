#pragma once
// Fixed-length N_Vector operations for the plant's CVODE (issue 7, README "Performance").
//
// CVODE does all its vector arithmetic through the N_Vector's table of operations. Debian's
// serial N_Vector runs every one of them as a generic loop of run-time length behind special
// cases; on the plant's 18-element state that overhead was a fifth of a walk's instructions
// (callgrind: the N_VLinearSum helpers alone 14 %, the weighted RMS norm 5 %). This installs,
// on a serial N_Vector of length model::kNx, operations of compile-time length that compute
// exactly what the serial ones compute, element by element in the same order:
//
//   linear sum   z = a x + b y, and for a = b:  z = a (x + y),  for a = −b:  z = a (x − y)
//                (the serial vector's two special cases that round differently from a x + b y;
//                its other special cases, a or b = ±1, in place or not, are a x + b y exactly)
//   scale z = c x, constant z = c, product, quotient, |x|, 1/x, x + b,
//   dot product, max norm, min (CVODE's error-weight check), weighted RMS norm
//   √(Σ (x_i w_i)² / N) and its local sum, summed left to right as the serial vector does.
//
// Clones made by CVODE copy the table, so every work vector of the integrator uses them. The
// results are bit-identical to the serial vector's (tests/plant/test_vector_ops.cpp checks
// every installed operation on random data and special values, and a landing plant; the
// basic gait's walk output is unchanged too). The file is compiled with -ffp-contract=off,
// so that a x + b y is never fused into one rounding even with -march=native. The others
// (the masked norm, L1 and weighted L2 norms, compare, inverse test, constraint mask, min
// quotient; fused and array operations are off) stay the serial vector's.
#include <nvector/nvector_serial.h>

namespace biped::plant {

// Replace the arithmetic operations of `v` (a serial N_Vector of length model::kNx) with
// the fixed-length ones. Throws std::invalid_argument for another length.
void install_fixed_length_ops(N_Vector v);

}  // namespace biped::plant
