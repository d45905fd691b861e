// What a model joint is, from its name: an SMPL body joint, a finger joint
// (SMPL-H / SMPL-X / MANO naming: left_index1, right_thumb3, index2, ...), the
// jaw or an eye (SMPL-X: jaw, left_eye_smplhf, right_eye_smplhf), or unknown.
// Priors and joint limits of a model of any skeleton are chosen by role, so a
// file's joint order never matters, only its names.
#pragma once

#include <string>

namespace mvfit {
struct Model;
}

namespace mvfit::fit {

enum class BodyPart { body = 0, hand = 1, face = 2, other = 3 };
enum class JointKind { body, finger, jaw, eye, other };

struct JointRole {
  int smpl = -1;           // index 0..23 of the SMPL joint of the same name, or -1
  BodyPart part = BodyPart::other;
  JointKind kind = JointKind::other;
  int side = 0;            // +1 left, -1 right (a left_ / right_ prefix), 0 neither
  bool thumb = false;
  int segment = 0;         // finger joints: 1 (knuckle) .. 3 (the last)
};

JointRole joint_role(const std::string& name);

// True when finger joint j of the model lies along -x from its parent at rest
// (a right hand in SMPL's axes): its flexion and spread signs are mirrored.
bool finger_mirrored(const Model& model, int joint);

}  // namespace mvfit::fit
