#pragma once
// The index of a recorded trajectory's sample at or after time t (the last one if t is past
// the end): the walk tests' way to compare two records at the same instant.
#include <cstddef>

#include "plant/recorder.hpp"

namespace biped::testing {

inline std::size_t sample_at(const plant::Trajectory& tr, double t) {
  std::size_t i = 0;
  while (i + 1 < tr.time_s.size() && tr.time_s[i] < t - 1e-9) ++i;
  return i;
}

}  // namespace biped::testing
