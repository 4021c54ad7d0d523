#include "model/model.hpp"

namespace biped::model {

const char* to_string(ContactMode m) {
  switch (m) {
    case ContactMode::kAir: return "air";
    case ContactMode::kStick: return "stick";
    case ContactMode::kSlideForward: return "slide_forward";
    case ContactMode::kSlideBackward: return "slide_backward";
  }
  return "unknown";
}

Model default_model(double mass_kg, double height_m) {
  Model m;
  m.body = winter_body(mass_kg, height_m);
  m.joints = default_joints();
  return m;
}

}  // namespace biped::model
