// Qualisys .qca.txt XML. Per <camera>: <transform> is the camera pose in the
// world (position x, y, z in millimetres; r11..r33), <intrinsic> is in 1/64
// pixel of the full sensor, <fov_video> crops it. Conventions (checked against
// the Pose2Sim demo's TOML of the same capture, docs/calibration.md):
//  - world -> camera R = diag(1, -1, -1) * [r_ij]: Qualisys cameras look along
//    -z with y up, OpenCV's along +z with y down;
//  - t = -R * position / 1000;
//  - fx = focalLengthU / 64, cx = centerPointU / 64 - fov_video.left (same in v);
//  - distortion coefficients / 64, as Pose2Sim converts them: reprojecting the
//    demo's detections favours them over the raw values (docs/calibration.md).
#include <tinyxml2.h>

#include <cmath>
#include <cstring>

#include "io/calib/detail.hpp"

namespace mvfit::calib::detail {
namespace {

double attr(const tinyxml2::XMLElement* e, const char* name, const std::string& who) {
  const char* s = e->Attribute(name);
  if (!s) fail(Errc::missing, who + ": <" + e->Name() + "> has no attribute '" + name + "'");
  double v;
  if (e->QueryDoubleAttribute(name, &v) != tinyxml2::XML_SUCCESS)
    fail(Errc::shape, who + ": <" + e->Name() + "> attribute " + name + "=\"" + s + "\" is not a number");
  if (!std::isfinite(v)) fail(Errc::nonfinite, who + ": <" + e->Name() + "> attribute " + name + " is not finite");
  return v;
}

const tinyxml2::XMLElement* child(const tinyxml2::XMLElement* e, const char* name, const std::string& who) {
  const tinyxml2::XMLElement* c = e->FirstChildElement(name);
  if (!c) fail(Errc::missing, who + ": missing <" + name + "> element");
  return c;
}

}  // namespace

std::vector<Camera> parse_qualisys(const std::string& text, const std::string& origin, double* unit_scale) {
  *unit_scale = 0.001;  // millimetres, by the format
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
    const std::string msg = origin + ":" + std::to_string(doc.ErrorLineNum()) + ": XML error: " + doc.ErrorStr();
    // A document cut short never closes its root element.
    if (text.find("</calibration>") == std::string::npos && text.find("<calibration") != std::string::npos)
      fail(Errc::truncated, msg + " (file ends before </calibration>)");
    fail(Errc::format, msg);
  }
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (!root || std::strcmp(root->Name(), "calibration") != 0)
    fail(Errc::format, origin + ": root element is not <calibration> (not a Qualisys .qca file)");
  const tinyxml2::XMLElement* cams = child(root, "cameras", origin);
  std::vector<Camera> out;
  int index = 0;
  for (const auto* e = cams->FirstChildElement("camera"); e; e = e->NextSiblingElement("camera"), ++index) {
    Camera c;
    const char* serial = e->Attribute("serial");
    c.name = serial && *serial ? serial : "camera_" + std::to_string(index);
    const std::string who = origin + ": camera " + std::to_string(index) + " ('" + c.name + "')";
    const auto* tr = child(e, "transform", who);
    const auto* in = child(e, "intrinsic", who);
    const auto* fov = child(e, "fov_video", who);
    Eigen::Matrix3d Rq;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const std::string n = "r" + std::to_string(i + 1) + std::to_string(j + 1);
        Rq(i, j) = attr(tr, n.c_str(), who);
      }
    const Eigen::Vector3d pos(attr(tr, "x", who), attr(tr, "y", who), attr(tr, "z", who));
    c.R = Eigen::Vector3d(1, -1, -1).asDiagonal() * Rq;
    c.t = -c.R * pos;  // millimetres; finish() scales to metres
    const double left = attr(fov, "left", who), top = attr(fov, "top", who);
    const double right = attr(fov, "right", who), bottom = attr(fov, "bottom", who);
    if (right < left || bottom < top) fail(Errc::inval, who + ": <fov_video> is empty");
    c.width = whole(right - left + 1, who + ": <fov_video> width");
    c.height = whole(bottom - top + 1, who + ": <fov_video> height");
    c.fx = attr(in, "focalLengthU", who) / 64.0;
    c.fy = attr(in, "focalLengthV", who) / 64.0;
    c.cx = attr(in, "centerPointU", who) / 64.0 - left;
    c.cy = attr(in, "centerPointV", who) / 64.0 - top;
    c.skew = in->Attribute("skew") ? attr(in, "skew", who) / 64.0 : 0.0;
    const double k3 = in->Attribute("radialDistortion3") ? attr(in, "radialDistortion3", who) : 0.0;
    set_distortion(c,
                   {attr(in, "radialDistortion1", who) / 64.0, attr(in, "radialDistortion2", who) / 64.0,
                    attr(in, "tangentalDistortion1", who) / 64.0, attr(in, "tangentalDistortion2", who) / 64.0,
                    k3 / 64.0},
                   false, who + ": <intrinsic>");
    out.push_back(std::move(c));
  }
  if (out.empty()) fail(Errc::missing, origin + ": <cameras> holds no <camera>");
  return out;
}

}  // namespace mvfit::calib::detail
