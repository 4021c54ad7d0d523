#include "store/trajectory.hpp"

#include <array>

#include "model/contact.hpp"
#include "model/types.hpp"

namespace biped::store {

namespace {

constexpr int kNumModes = 4;  // model::ContactMode: air, stick, slide_forward, slide_backward

template <std::size_t K>
std::vector<std::string> names(const std::array<const char*, K>& a) {
  return std::vector<std::string>(a.begin(), a.end());
}

// Rows of K values, flattened row-major.
template <typename T, std::size_t K>
std::vector<T> flatten(const std::vector<std::array<T, K>>& rows) {
  std::vector<T> v;
  v.reserve(rows.size() * K);
  for (const auto& r : rows) v.insert(v.end(), r.begin(), r.end());
  return v;
}

template <typename T, std::size_t K>
std::vector<std::array<T, K>> unflatten(const std::vector<T>& v) {
  std::vector<std::array<T, K>> rows(v.size() / K);
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t k = 0; k < K; ++k) rows[i][k] = v[i * K + k];
  return rows;
}

[[noreturn]] void fail(const Group& g, const std::string& func, const std::string& what) {
  throw StoreError("store: " + func + ": " + what + " (object '" + g.path() + "' in file '" +
                   g.file_path() + "')");
}

void check_samples(const Group& g, const char* field, std::size_t size, std::size_t n) {
  if (size != n)
    fail(g, "write_trajectory",
         "field '" + std::string(field) + "' has " + std::to_string(size) + " samples, time_s has " +
             std::to_string(n));
}

// Units of q ("m, m, rad, ...") and of q̇ ("m/s, m/s, rad/s, ...").
std::string coordinate_units(const char* length, const char* angle) {
  std::vector<std::string> u;
  for (int i = 0; i < model::kNq; ++i) u.emplace_back(i < model::kPhiTrunk ? length : angle);
  return join(u);
}

// Reads a dataset of the expected shape (any hsize_t of `expect` equal to kAny is free).
constexpr hsize_t kAny = ~hsize_t{0};
template <typename T>
std::vector<T> read_shaped(const Group& g, const std::string& name, const std::vector<hsize_t>& expect) {
  Array<T> a = g.read_array<T>(name);
  bool ok = a.shape.size() == expect.size();
  for (std::size_t i = 0; ok && i < expect.size(); ++i) ok = expect[i] == kAny || expect[i] == a.shape[i];
  if (!ok) {
    std::vector<std::string> got, want;
    for (hsize_t d : a.shape) got.push_back(std::to_string(d));
    for (hsize_t d : expect) want.push_back(d == kAny ? "*" : std::to_string(d));
    fail(g, "read_trajectory",
         "dataset '" + name + "' has shape (" + join(got) + "), expected (" + join(want) + ")");
  }
  return std::move(a.data);
}

}  // namespace

std::vector<std::string> contact_mode_names() {
  std::vector<std::string> v;
  for (int m = 0; m < kNumModes; ++m) v.emplace_back(model::to_string(static_cast<model::ContactMode>(m)));
  return v;
}

void write_trajectory(Group& g, const plant::Trajectory& tr, const ArrayOptions& opt) {
  using model::kNq;
  using model::kNumContacts;
  using model::kNumJoints;
  const std::size_t n = tr.time_s.size();
  check_samples(g, "q", tr.q.size(), n);
  check_samples(g, "qd", tr.qd.size(), n);
  check_samples(g, "u_Nm", tr.u_Nm.size(), n);
  check_samples(g, "passive_moment_Nm", tr.passive_moment_Nm.size(), n);
  check_samples(g, "joint_moment_Nm", tr.joint_moment_Nm.size(), n);
  check_samples(g, "joint_angle_rad", tr.joint_angle_rad.size(), n);
  check_samples(g, "grf_N", tr.grf_N.size(), n);
  check_samples(g, "contact_mode", tr.contact_mode.size(), n);
  check_samples(g, "com_m", tr.com_m.size(), n);
  check_samples(g, "com_vel_m_per_s", tr.com_vel_m_per_s.size(), n);

  const hsize_t N = n;
  const std::vector<std::string> coords = names(model::kCoordNames);
  const std::vector<std::string> joints = names(model::kJointNames);
  const std::vector<std::string> points = names(model::kContactNames);
  const std::vector<std::string> modes = contact_mode_names();
  const std::vector<std::string> sample_coord{"sample", "coordinate"};
  const std::vector<std::string> sample_joint{"sample", "joint"};
  const std::vector<std::string> xy{"x", "y"};

  g.write_attr_int64("samples", static_cast<std::int64_t>(n));
  g.write_attr_int64("format_version", kTrajectoryFormatVersion);

  // samples
  Dataset d = g.write_array("time", tr.time_s, {N}, opt);
  d.describe("s");
  d.write_attr_string("description", "simulated time of each sample");

  d = g.write_array("q", flatten(tr.q), {N, kNq}, opt);
  d.describe(coordinate_units("m", "rad"), sample_coord, coords);
  d.write_attr_string("description",
                      "generalized coordinates: hip position, absolute segment angles from the vertical "
                      "(counter-clockwise positive)");

  d = g.write_array("qd", flatten(tr.qd), {N, kNq}, opt);
  d.describe(coordinate_units("m/s", "rad/s"), sample_coord, coords);
  d.write_attr_string("description", "generalized velocities, time derivative of q");

  d = g.write_array("u", flatten(tr.u_Nm), {N, kNumJoints}, opt);
  d.describe("N m", sample_joint, joints);
  d.write_attr_string("description", "active joint torque (zero for passive joints), on the distal segment");

  d = g.write_array("passive_moment", flatten(tr.passive_moment_Nm), {N, kNumJoints}, opt);
  d.describe("N m", sample_joint, joints);
  d.write_attr_string("description", "passive joint moment (springs, dampers, range-of-motion stops)");

  d = g.write_array("joint_moment", flatten(tr.joint_moment_Nm), {N, kNumJoints}, opt);
  d.describe("N m", sample_joint, joints);
  d.write_attr_string("description", "net joint moment, active + passive");

  d = g.write_array("joint_angle", flatten(tr.joint_angle_rad), {N, kNumJoints}, opt);
  d.describe("rad", sample_joint, joints);
  d.write_attr_string("description", "joint angle, distal minus proximal segment angle");

  d = g.write_array("grf", flatten(tr.grf_N), {N, kNumContacts, 2}, opt);
  d.describe("N", {"sample", "point", "component"}, points, {"fx", "fy"});
  d.write_attr_string("description", "ground reaction force on each contact point, world frame");

  d = g.write_array("contact_mode", flatten(tr.contact_mode), {N, kNumContacts}, opt);
  d.describe("1", {"sample", "point"}, points);
  d.write_attr_strings("value_names", modes);
  d.write_attr_string("description", "contact mode of each point; value v is value_names[v]");

  d = g.write_array("com", flatten(tr.com_m), {N, 2}, opt);
  d.describe("m", {"sample", "axis"}, xy);
  d.write_attr_string("description", "whole-body centre of mass, world frame");

  d = g.write_array("com_velocity", flatten(tr.com_vel_m_per_s), {N, 2}, opt);
  d.describe("m/s", {"sample", "axis"}, xy);
  d.write_attr_string("description", "whole-body centre-of-mass velocity, world frame");

  // events
  std::vector<double> et;
  std::vector<std::int32_t> ep;
  std::vector<std::uint8_t> ef, eto;
  for (const plant::ContactEvent& e : tr.events) {
    et.push_back(e.t_s);
    ep.push_back(static_cast<std::int32_t>(e.point));
    ef.push_back(static_cast<std::uint8_t>(e.from));
    eto.push_back(static_cast<std::uint8_t>(e.to));
  }
  Group ev = g.create_group("events");
  ev.write_attr_int64("count", static_cast<std::int64_t>(tr.events.size()));
  ev.write_attr_string("description", "contact mode switches, one entry per switch of one point");
  d = ev.write_vector("time", et, opt);
  d.describe("s");
  d.write_attr_string("description", "time of the switch");
  d = ev.write_vector("point", ep, opt);
  d.describe("1");
  d.write_attr_strings("value_names", points);
  d.write_attr_string("description", "contact point; value v is value_names[v]");
  d = ev.write_vector("from", ef, opt);
  d.describe("1");
  d.write_attr_strings("value_names", modes);
  d.write_attr_string("description", "mode before the switch; value v is value_names[v]");
  d = ev.write_vector("to", eto, opt);
  d.describe("1");
  d.write_attr_strings("value_names", modes);
  d.write_attr_string("description", "mode after the switch; value v is value_names[v]");
}

plant::Trajectory read_trajectory(const Group& g) {
  using model::kNq;
  using model::kNumContacts;
  using model::kNumJoints;
  plant::Trajectory tr;
  tr.time_s = read_shaped<double>(g, "time", {kAny});
  const hsize_t N = tr.time_s.size();
  tr.q = unflatten<double, kNq>(read_shaped<double>(g, "q", {N, kNq}));
  tr.qd = unflatten<double, kNq>(read_shaped<double>(g, "qd", {N, kNq}));
  tr.u_Nm = unflatten<double, kNumJoints>(read_shaped<double>(g, "u", {N, kNumJoints}));
  tr.passive_moment_Nm = unflatten<double, kNumJoints>(read_shaped<double>(g, "passive_moment", {N, kNumJoints}));
  tr.joint_moment_Nm = unflatten<double, kNumJoints>(read_shaped<double>(g, "joint_moment", {N, kNumJoints}));
  tr.joint_angle_rad = unflatten<double, kNumJoints>(read_shaped<double>(g, "joint_angle", {N, kNumJoints}));
  tr.grf_N = unflatten<double, 2 * kNumContacts>(read_shaped<double>(g, "grf", {N, kNumContacts, 2}));
  tr.contact_mode =
      unflatten<std::uint8_t, kNumContacts>(read_shaped<std::uint8_t>(g, "contact_mode", {N, kNumContacts}));
  tr.com_m = unflatten<double, 2>(read_shaped<double>(g, "com", {N, 2}));
  tr.com_vel_m_per_s = unflatten<double, 2>(read_shaped<double>(g, "com_velocity", {N, 2}));
  for (const auto& row : tr.contact_mode)
    for (std::uint8_t m : row)
      if (m >= kNumModes) fail(g, "read_trajectory", "contact_mode holds " + std::to_string(m) + ", not a mode");

  const Group ev = g.open_group("events");
  const std::vector<double> et = read_shaped<double>(ev, "time", {kAny});
  const hsize_t E = et.size();
  const std::vector<std::int32_t> ep = read_shaped<std::int32_t>(ev, "point", {E});
  const std::vector<std::uint8_t> ef = read_shaped<std::uint8_t>(ev, "from", {E});
  const std::vector<std::uint8_t> eto = read_shaped<std::uint8_t>(ev, "to", {E});
  tr.events.resize(E);
  for (std::size_t i = 0; i < E; ++i) {
    if (ep[i] < 0 || ep[i] >= kNumContacts || ef[i] >= kNumModes || eto[i] >= kNumModes)
      fail(ev, "read_trajectory", "event " + std::to_string(i) + " names no contact point or mode");
    tr.events[i].t_s = et[i];
    tr.events[i].point = ep[i];
    tr.events[i].from = static_cast<model::ContactMode>(ef[i]);
    tr.events[i].to = static_cast<model::ContactMode>(eto[i]);
  }
  return tr;
}

}  // namespace biped::store
