#pragma once
// A run's recorded trajectory (plant::Trajectory) in HDF5: the layout of /runs/<i>/ that
// `biped simulate -o` and `biped sweep` write (DESIGN.md, "Interface").
//
// N samples, E events. Every dataset carries "units" and "description"; 2-D and 3-D ones
// also "dims" (axis names) and "columns" (names along axis 1), 3-D ones "components"
// (names along axis 2); enum-valued integers carry "value_names" (value v is value_names[v]).
//
//   path                 shape     type     units                       columns / values
//   time                 N         f64      s
//   q                    N×9       f64      m, m, rad × 7               model::kCoordNames
//   qd                   N×9       f64      m/s, m/s, rad/s × 7         model::kCoordNames
//   u                    N×6       f64      N m                         model::kJointNames
//   passive_moment       N×6       f64      N m                         model::kJointNames
//   joint_moment         N×6       f64      N m (active + passive)      model::kJointNames
//   joint_angle          N×6       f64      rad                         model::kJointNames
//   grf                  N×4×2     f64      N                           kContactNames × (fx, fy)
//   contact_mode         N×4       u8       1                           kContactNames; air, stick,
//                                                                       slide_forward, slide_backward
//   com                  N×2       f64      m                           x, y
//   com_velocity         N×2       f64      m/s                         x, y
//   events/time          E         f64      s
//   events/point         E         i32      1                           value_names kContactNames
//   events/from          E         u8       1                           value_names contact modes
//   events/to            E         u8       1                           value_names contact modes
//
// Group attributes: "samples" (N, int64), "format_version" (1, int64); events: "count" (E).
#include "plant/recorder.hpp"
#include "store/hdf5.hpp"

namespace biped::store {

inline constexpr std::int64_t kTrajectoryFormatVersion = 1;

// Writes tr into g (which must not yet hold these names). Throws StoreError if a field of tr
// does not have one entry per sample.
void write_trajectory(Group& g, const plant::Trajectory& tr, const ArrayOptions& options = {});

// Reads back what write_trajectory wrote; throws StoreError on a missing dataset or a shape
// that does not match the layout.
plant::Trajectory read_trajectory(const Group& g);

// The names of the contact modes, indexed by model::ContactMode's value.
std::vector<std::string> contact_mode_names();

}  // namespace biped::store
