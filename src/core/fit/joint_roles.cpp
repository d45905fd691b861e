#include "core/fit/joint_roles.hpp"

#include <cstring>

#include "core/model/model.hpp"

namespace mvfit::fit {

JointRole joint_role(const std::string& name) {
  JointRole r;
  std::string rest = name;
  if (rest.rfind("left_", 0) == 0) {
    r.side = 1;
    rest = rest.substr(5);
  } else if (rest.rfind("right_", 0) == 0) {
    r.side = -1;
    rest = rest.substr(6);
  }
  for (int k = 0; k < kSmplJoints; ++k)
    if (name == joint_name(k)) {
      r.smpl = k;
      r.part = BodyPart::body;
      r.kind = JointKind::body;
      return r;
    }
  if (rest == "jaw") {
    r.part = BodyPart::face;
    r.kind = JointKind::jaw;
    return r;
  }
  if (rest == "eye_smplhf" || rest == "eye") {
    r.part = BodyPart::face;
    r.kind = JointKind::eye;
    return r;
  }
  for (const char* f : {"thumb", "index", "middle", "ring", "pinky"}) {
    const size_t n = std::strlen(f);
    if (rest.size() == n + 1 && rest.compare(0, n, f) == 0 && rest[n] >= '1' && rest[n] <= '3') {
      r.part = BodyPart::hand;
      r.kind = JointKind::finger;
      r.thumb = std::strcmp(f, "thumb") == 0;
      r.segment = rest[n] - '0';
      return r;
    }
  }
  if (rest == "wrist") {  // MANO's root
    r.part = BodyPart::hand;
    r.kind = JointKind::other;
  }
  return r;
}

bool finger_mirrored(const Model& model, int joint) {
  const int p = model.parents[static_cast<size_t>(joint)];
  if (p < 0) return false;
  return model.j_template(joint, 0) - model.j_template(p, 0) < 0.0;
}

}  // namespace mvfit::fit
