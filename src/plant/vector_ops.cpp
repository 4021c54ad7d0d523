// Fixed-length N_Vector operations: see vector_ops.hpp. Compiled with -ffp-contract=off
// (CMakeLists.txt) so that every expression rounds exactly as written.
#include "plant/vector_ops.hpp"

#include <cmath>
#include <stdexcept>

#include "model/types.hpp"

namespace biped::plant {

namespace {

constexpr int kN = model::kNx;

inline double* data(N_Vector v) { return NV_DATA_S(v); }

void linear_sum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  if (a == b) {
    for (int i = 0; i < kN; ++i) zd[i] = a * (xd[i] + yd[i]);
  } else if (a == -b) {
    for (int i = 0; i < kN; ++i) zd[i] = a * (xd[i] - yd[i]);
  } else {
    for (int i = 0; i < kN; ++i) zd[i] = a * xd[i] + b * yd[i];
  }
}

void constant(realtype c, N_Vector z) {
  double* zd = data(z);
  for (int i = 0; i < kN; ++i) zd[i] = c;
}

void product(N_Vector x, N_Vector y, N_Vector z) {
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  for (int i = 0; i < kN; ++i) zd[i] = xd[i] * yd[i];
}

void quotient(N_Vector x, N_Vector y, N_Vector z) {
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  for (int i = 0; i < kN; ++i) zd[i] = xd[i] / yd[i];
}

void scale(realtype c, N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (int i = 0; i < kN; ++i) zd[i] = c * xd[i];
}

void absolute(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (int i = 0; i < kN; ++i) zd[i] = std::fabs(xd[i]);
}

void inverse(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (int i = 0; i < kN; ++i) zd[i] = 1.0 / xd[i];
}

void add_constant(N_Vector x, realtype b, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (int i = 0; i < kN; ++i) zd[i] = xd[i] + b;
}

realtype dot(N_Vector x, N_Vector y) {
  const double* xd = data(x);
  const double* yd = data(y);
  double sum = 0.0;
  for (int i = 0; i < kN; ++i) sum += xd[i] * yd[i];
  return sum;
}

realtype max_norm(N_Vector x) {
  const double* xd = data(x);
  double m = 0.0;
  for (int i = 0; i < kN; ++i)
    if (std::fabs(xd[i]) > m) m = std::fabs(xd[i]);
  return m;
}

realtype minimum(N_Vector x) {
  const double* xd = data(x);
  double m = xd[0];
  for (int i = 1; i < kN; ++i)
    if (xd[i] < m) m = xd[i];
  return m;
}

realtype weighted_square_sum(N_Vector x, N_Vector w) {
  const double* xd = data(x);
  const double* wd = data(w);
  double sum = 0.0;
  for (int i = 0; i < kN; ++i) {
    const double p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

realtype weighted_rms_norm(N_Vector x, N_Vector w) {
  return std::sqrt(weighted_square_sum(x, w) / static_cast<double>(kN));
}

}  // namespace

void install_fixed_length_ops(N_Vector v) {
  if (v == nullptr || N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL || NV_LENGTH_S(v) != kN)
    throw std::invalid_argument("install_fixed_length_ops: not a serial N_Vector of length 18");
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = linear_sum;
  ops->nvconst = constant;
  ops->nvprod = product;
  ops->nvdiv = quotient;
  ops->nvscale = scale;
  ops->nvabs = absolute;
  ops->nvinv = inverse;
  ops->nvaddconst = add_constant;
  ops->nvdotprod = dot;
  ops->nvdotprodlocal = dot;
  ops->nvmaxnorm = max_norm;
  ops->nvmaxnormlocal = max_norm;
  ops->nvmin = minimum;
  ops->nvminlocal = minimum;
  ops->nvwrmsnorm = weighted_rms_norm;
  ops->nvwsqrsumlocal = weighted_square_sum;
}

}  // namespace biped::plant
