// A reported point of a fit, named the way joint maps and offset files name it:
// "joint:<joint name>" (a joint of the model; SMPL's 24 unless a model is given)
// or "keypoint:<layout keypoint name>". Fits report their points as one array,
// the model's J joints first and the layout's K keypoints after them: a
// resolved reference is a row of that array.
#pragma once

#include <string>
#include <vector>

namespace mvfit {
struct Layout;
struct Model;
}  // namespace mvfit

namespace mvfit::offsets {

struct PointRef {
  enum class Kind : int { joint = 0, keypoint = 1 };
  Kind kind = Kind::joint;
  std::string name;  // SMPL joint name or layout keypoint name
  bool operator==(const PointRef& o) const { return kind == o.kind && name == o.name; }
};

// Parses "joint:left_hip" / "keypoint:LHip". Errc::inval naming `where` for a
// missing or unknown prefix or an empty name; Errc::notfound for a joint name
// of no SMPL-family model (SMPL, SMPL-H, SMPL-X; the message lists SMPL's).
PointRef parse_point(const std::string& text, const std::string& where);
std::string format_point(const PointRef& p);

// Row of p in the reported points of `model` (joints 0..J-1, keypoint k at
// J + k; model null: SMPL's 24 joints). layout may be null when no keypoint is
// named. Errc::notfound naming `where` for a joint the model or a keypoint the
// layout lacks; Errc::inval for a keypoint without a layout.
int point_row(const PointRef& p, const Layout* layout, const std::string& where,
              const Model* model = nullptr);

// The joint whose frame the point rides on (docs/offsets.md): a joint's
// position is fixed in its parent's frame (the pelvis: its own); a layout
// keypoint follows the attachment term with the largest |coefficient| - a
// joint term like that joint, a landmark like the joint with the largest
// skinning weight at its vertex. A keypoint the model cannot attach (missing
// landmark) rides on the pelvis; its fitted position is NaN anyway. The carrier
// is always one of SMPL's joints (same name and index in the model; body joints
// of SMPL-H and SMPL-X are): a finger rides on the nearest such ancestor.
int carrier_joint(const PointRef& p, const Model& model, const Layout* layout);

}  // namespace mvfit::offsets
