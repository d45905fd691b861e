// MMPose / RTMPose prediction JSON (see keypoint_json.hpp for the errors).
//
// What mmpose writes (split_instances() in mmpose/structures/utils.py gives each
// instance as {"keypoints": [[x, y], ...], "keypoint_scores": [...], "bbox":
// [[x0, y0, x1, y1]], "bbox_score": s}):
//  - demo/topdown_demo_with_mmdet.py --save-predictions on an image:
//    {"meta_info": {...}, "instance_info": [instance, ...]}
//  - the same on a video: {"meta_info": ..., "instance_info": [{"frame_id": 1,
//    "instances": [instance, ...]}, ...]}
//  - MMPoseInferencer(save_pred=True): per image a list of instances, per video
//    a list of {"frame_id", "instances"}.
#include <string>
#include <vector>

#include "core/common/error.hpp"
#include "io/json_document.hpp"
#include "io/keypoints/keypoint_checks.hpp"
#include "io/keypoints/keypoint_json.hpp"

namespace mvfit::io {

namespace {

using nlohmann::json;
using namespace detail;

// The array of instances or frames of a document, or null if it is none of mmpose's.
const json* mmpose_list(const json& doc) {
  if (doc.is_object()) {
    auto it = doc.find("instance_info");
    return it == doc.end() ? nullptr : &*it;
  }
  return doc.is_array() ? &doc : nullptr;
}

bool is_frame(const json& e) { return e.is_object() && e.contains("instances"); }

Person2D instance(const json& p, const std::string& where, int expected_k, int& file_k) {
  if (!p.is_object())
    fail(Errc::format, where + " is a " + std::string(type_name(p)) + ", expected an object");
  auto kit = p.find("keypoints");
  auto sit = p.find("keypoint_scores");
  if (kit == p.end()) fail(Errc::missing, where + " has no \"keypoints\"");
  if (sit == p.end()) fail(Errc::missing, where + " has no \"keypoint_scores\"");
  const std::string kw = where + ".keypoints", sw = where + ".keypoint_scores";
  if (!kit->is_array())
    fail(Errc::shape, kw + " is a " + std::string(type_name(*kit)) + ", expected an array");
  if (!sit->is_array())
    fail(Errc::shape, sw + " is a " + std::string(type_name(*sit)) + ", expected an array");
  const int k = static_cast<int>(kit->size());
  check_k(k, expected_k, file_k, kw);
  if (static_cast<int>(sit->size()) != k)
    fail(Errc::shape, sw + " has " + std::to_string(sit->size()) + " scores for " + std::to_string(k) +
                          " keypoints");
  Person2D person;
  person.id = person_id(p, "track_id");
  person.keypoints.resize(3 * static_cast<size_t>(k));
  for (int j = 0; j < k; ++j) {
    const json& row = (*kit)[j];
    const std::string rw = kw + "[" + std::to_string(j) + "]";
    if (!row.is_array())
      fail(Errc::shape, rw + " is a " + std::string(type_name(row)) + ", expected [x, y]");
    if (row.size() != 2)
      fail(Errc::shape, rw + " has " + std::to_string(row.size()) + " values, expected 2 (x, y)");
    person.keypoints[3 * j] = number(row[0], rw + "[0]");
    person.keypoints[3 * j + 1] = number(row[1], rw + "[1]");
    const std::string cw = sw + "[" + std::to_string(j) + "]";
    person.keypoints[3 * j + 2] = number((*sit)[j], cw);
    check_conf(person.keypoints[3 * j + 2], cw);
  }
  return person;
}

std::vector<Person2D> instances(const json& list, const std::string& where, int expected_k) {
  if (!list.is_array())
    fail(Errc::format, where + " is a " + std::string(type_name(list)) + ", expected an array");
  std::vector<Person2D> out;
  int file_k = -1;
  for (size_t i = 0; i < list.size(); ++i)
    out.push_back(instance(list[i], where + "[" + std::to_string(i) + "]", expected_k, file_k));
  return out;
}

std::vector<KeypointFrame> frames_of(const json& doc, const std::string& source, int expected_k) {
  const json* list = mmpose_list(doc);
  if (!list) {
    if (doc.is_object()) fail(Errc::missing, source + ": no \"instance_info\" key (MMPose predictions)");
    fail(Errc::format, source + ": top level is a " + std::string(type_name(doc)) +
                           ", expected MMPose predictions (an object with \"instance_info\" or a list)");
  }
  const std::string where = source + (doc.is_object() ? ": instance_info" : ": top level");
  if (!list->is_array())
    fail(Errc::format, where + " is a " + std::string(type_name(*list)) + ", expected an array");
  std::vector<KeypointFrame> frames;
  if (list->empty() || !is_frame((*list)[0])) {  // one image: a list of instances
    frames.push_back({0, instances(*list, where, expected_k)});
    return frames;
  }
  for (size_t f = 0; f < list->size(); ++f) {
    const json& e = (*list)[f];
    const std::string fw = where + "[" + std::to_string(f) + "]";
    if (!is_frame(e)) fail(Errc::format, fw + " is not a frame ({\"frame_id\", \"instances\"}) like " + where + "[0]");
    auto id = e.find("frame_id");
    if (id == e.end()) fail(Errc::missing, fw + " has no \"frame_id\"");
    if (!id->is_number_integer()) fail(Errc::format, fw + ".frame_id is not an integer");
    frames.push_back({id->get<long>(), instances(e["instances"], fw + ".instances", expected_k)});
    if (frames.size() > 1 && frames.back().frame <= frames[frames.size() - 2].frame)
      fail(Errc::format, fw + ".frame_id " + std::to_string(frames.back().frame) +
                             " does not follow the previous frame's");
  }
  return frames;
}

}  // namespace

bool looks_like_mmpose(const nlohmann::json& doc) {
  if (doc.is_object()) return doc.contains("instance_info");
  if (!doc.is_array() || doc.empty() || !doc[0].is_object()) return false;
  return doc[0].contains("keypoint_scores") || doc[0].contains("instances");
}

std::vector<Person2D> mmpose_people(const nlohmann::json& doc, const std::string& source, int expected_k) {
  std::vector<KeypointFrame> frames = frames_of(doc, source, expected_k);
  if (frames.size() != 1)
    fail(Errc::format, source + ": holds " + std::to_string(frames.size()) +
                           " frames (MMPose's video output); one frame per file is read here, "
                           "read_mmpose_frames reads them all");
  return std::move(frames[0].people);
}

std::vector<KeypointFrame> parse_mmpose_frames(const std::string& text, const std::string& source,
                                               int expected_k) {
  return frames_of(parse_json_document(text, source), source, expected_k);
}

std::vector<KeypointFrame> read_mmpose_frames(const std::string& path, int expected_k) {
  return parse_mmpose_frames(read_text_file(path), path, expected_k);
}

}  // namespace mvfit::io
