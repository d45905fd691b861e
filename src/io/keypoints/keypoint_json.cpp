// OpenPose and EasyMocap keypoint JSON parsing (see keypoint_json.hpp for the errors).
#include "io/keypoints/keypoint_json.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "core/common/error.hpp"
#include "io/json_document.hpp"
#include "io/keypoints/keypoint_checks.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace mvfit::io {

using nlohmann::json;

namespace detail {

const char* type_name(const json& j) { return j.type_name(); }

// One value of a keypoint array, checked.
double number(const json& v, const std::string& where) {
  if (!v.is_number())
    fail(Errc::shape, where + " is a " + type_name(v) + ", expected a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(Errc::nonfinite, where + " is not finite");
  return d;
}

void check_k(int k, int expected_k, int& file_k, const std::string& where) {
  if (k == 0) fail(Errc::shape, where + " is empty (no keypoints)");
  if (expected_k > 0 && k != expected_k)
    fail(Errc::shape, where + " has " + std::to_string(k) + " keypoints, the layout has " +
                          std::to_string(expected_k));
  if (file_k >= 0 && k != file_k)
    fail(Errc::shape, where + " has " + std::to_string(k) + " keypoints, an earlier person " +
                          std::to_string(file_k));
  file_k = k;
}

void check_conf(double c, const std::string& where) {
  if (c < 0) fail(Errc::format, where + ": confidence " + std::to_string(c) + " is negative");
}

int person_id(const json& p, const char* key) {
  auto it = p.find(key);
  if (it == p.end()) return -1;
  const json& v = it->is_array() && !it->empty() ? (*it)[0] : *it;
  return v.is_number_integer() ? v.get<int>() : -1;
}

}  // namespace detail

namespace {

using namespace detail;

// One flat K x [x, y, c] array of person p, appended to out, checked; returns K.
// want >= 0: the array must hold that many points, and an absent or empty one
// stands for nobody detected (zeros), as OpenPose writes when it finds no hand.
int flat_points(const json& p, const char* key, const std::string& where, int want,
                std::vector<double>& out) {
  auto kit = p.find(key);
  const std::string kw = where + "." + key;
  if (kit == p.end() && want < 0) fail(Errc::missing, where + " has no \"" + key + "\"");
  if (want >= 0 && (kit == p.end() || (kit->is_array() && kit->empty()))) {
    out.resize(out.size() + 3 * static_cast<size_t>(want), 0.0);
    return want;
  }
  if (!kit->is_array())
    fail(Errc::shape, kw + " is a " + std::string(type_name(*kit)) + ", expected an array");
  if (kit->size() % 3 != 0)
    fail(Errc::shape, kw + " has " + std::to_string(kit->size()) +
                          " values, not a multiple of 3 (x, y, confidence)");
  const int k = static_cast<int>(kit->size() / 3);
  if (want >= 0 && k != want)
    fail(Errc::shape, kw + " has " + std::to_string(k) + " keypoints, expected " + std::to_string(want));
  const size_t base = out.size();
  out.resize(base + kit->size());
  for (size_t j = 0; j < kit->size(); ++j)
    out[base + j] = number((*kit)[j], kw + "[" + std::to_string(j) + "]");
  for (int j = 0; j < k; ++j) check_conf(out[base + 3 * j + 2], kw + " keypoint " + std::to_string(j));
  return k;
}

// BODY_25_HANDS_FACE (core/layout/builtin_whole.cpp): OpenPose's body, hands
// and face arrays concatenated.
constexpr int kOpenPoseBody = 25, kOpenPoseHand = 21, kOpenPoseFace = 70;
constexpr int kOpenPoseWhole = kOpenPoseBody + 2 * kOpenPoseHand + kOpenPoseFace;  // 137

std::vector<Person2D> openpose_people(const json& doc, const std::string& source, int expected_k) {
  if (!doc.is_object())
    fail(Errc::format, source + ": top level is a " + std::string(type_name(doc)) +
                           ", expected an OpenPose object with \"people\"");
  auto pit = doc.find("people");
  if (pit == doc.end()) fail(Errc::missing, source + ": no \"people\" key");
  if (!pit->is_array())
    fail(Errc::format, source + ": \"people\" is a " + std::string(type_name(*pit)) +
                           ", expected an array");
  std::vector<Person2D> out;
  int file_k = -1;
  for (size_t i = 0; i < pit->size(); ++i) {
    const json& p = (*pit)[i];
    const std::string where = source + ": people[" + std::to_string(i) + "]";
    if (!p.is_object())
      fail(Errc::format, where + " is a " + std::string(type_name(p)) + ", expected an object");
    Person2D person;
    person.id = person_id(p, "person_id");
    int k = flat_points(p, "pose_keypoints_2d", where, -1, person.keypoints);
    if (expected_k == kOpenPoseWhole && k == kOpenPoseBody) {
      k += flat_points(p, "hand_left_keypoints_2d", where, kOpenPoseHand, person.keypoints);
      k += flat_points(p, "hand_right_keypoints_2d", where, kOpenPoseHand, person.keypoints);
      k += flat_points(p, "face_keypoints_2d", where, kOpenPoseFace, person.keypoints);
    }
    check_k(k, expected_k, file_k, where + ".pose_keypoints_2d");
    out.push_back(std::move(person));
  }
  return out;
}

std::vector<Person2D> easymocap_people(const json& doc, const std::string& source,
                                       int expected_k) {
  const json* annots = &doc;
  if (doc.is_object()) {
    auto it = doc.find("annots");
    if (it == doc.end()) fail(Errc::missing, source + ": no \"annots\" key");
    annots = &*it;
  } else if (!doc.is_array()) {
    fail(Errc::format, source + ": top level is a " + std::string(type_name(doc)) +
                           ", expected an EasyMocap object with \"annots\"");
  }
  if (!annots->is_array())
    fail(Errc::format, source + ": \"annots\" is a " + std::string(type_name(*annots)) +
                           ", expected an array");
  std::vector<Person2D> out;
  int file_k = -1;
  for (size_t i = 0; i < annots->size(); ++i) {
    const json& p = (*annots)[i];
    const std::string where = source + ": annots[" + std::to_string(i) + "]";
    if (!p.is_object())
      fail(Errc::format, where + " is a " + std::string(type_name(p)) + ", expected an object");
    // EasyMocap's own reader accepts "keypoints2d" for "keypoints" and "id" for
    // "personID"; so do we.
    auto kit = p.find("keypoints");
    std::string kw = where + ".keypoints";
    if (kit == p.end()) {
      kit = p.find("keypoints2d");
      kw = where + ".keypoints2d";
    }
    if (kit == p.end()) fail(Errc::missing, where + " has no \"keypoints\"");
    if (!kit->is_array())
      fail(Errc::shape, kw + " is a " + std::string(type_name(*kit)) + ", expected an array");
    const int k = static_cast<int>(kit->size());
    check_k(k, expected_k, file_k, kw);
    Person2D person;
    person.id = p.contains("id") ? person_id(p, "id") : person_id(p, "personID");
    person.keypoints.resize(3 * static_cast<size_t>(k));
    for (int j = 0; j < k; ++j) {
      const json& row = (*kit)[j];
      const std::string rw = kw + "[" + std::to_string(j) + "]";
      if (!row.is_array())
        fail(Errc::shape, rw + " is a " + std::string(type_name(row)) + ", expected [x, y, c]");
      if (row.size() != 3)
        fail(Errc::shape, rw + " has " + std::to_string(row.size()) + " values, expected 3 (x, y, c)");
      for (int c = 0; c < 3; ++c)
        person.keypoints[3 * j + c] = number(row[c], rw + "[" + std::to_string(c) + "]");
      check_conf(person.keypoints[3 * j + 2], rw);
    }
    out.push_back(std::move(person));
  }
  return out;
}

}  // namespace

std::vector<Person2D> parse_openpose(const std::string& text, const std::string& source,
                                     int expected_k) {
  return openpose_people(parse_json_document(text, source), source, expected_k);
}

std::vector<Person2D> parse_easymocap(const std::string& text, const std::string& source,
                                      int expected_k) {
  return easymocap_people(parse_json_document(text, source), source, expected_k);
}

std::vector<Person2D> parse_keypoint_json(const std::string& text, const std::string& source,
                                          int expected_k, KeypointFormat format) {
  const json doc = parse_json_document(text, source);
  if (format == KeypointFormat::openpose) return openpose_people(doc, source, expected_k);
  if (format == KeypointFormat::easymocap) return easymocap_people(doc, source, expected_k);
  if (format == KeypointFormat::mmpose || (format == KeypointFormat::automatic && looks_like_mmpose(doc)))
    return mmpose_people(doc, source, expected_k);
  if (doc.is_array() || (doc.is_object() && doc.contains("annots")))
    return easymocap_people(doc, source, expected_k);
  if (doc.is_object() && doc.contains("people")) return openpose_people(doc, source, expected_k);
  if (!doc.is_object())
    fail(Errc::format, source + ": top level is a " + std::string(type_name(doc)) +
                           ", expected an OpenPose, EasyMocap or MMPose object");
  fail(Errc::missing, source + ": neither \"people\" (OpenPose), \"annots\" (EasyMocap) nor \"instance_info\" (MMPose) found");
}

void check_json_nesting(const std::string& text, const std::string& source) {
  constexpr int kMaxDepth = 100;
  int depth = 0;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxDepth)
        fail(Errc::format, source + ": JSON nested deeper than " + std::to_string(kMaxDepth) +
                               " levels at byte " + std::to_string(i));
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

nlohmann::json parse_json_document(const std::string& text, const std::string& source) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    fail(Errc::format, source + ": empty input (no JSON document)");
  check_json_nesting(text, source);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann reports the byte after the last one read: past the end = cut short.
    if (e.byte > text.size() || std::strstr(e.what(), "unexpected end of input"))
      fail(Errc::truncated, source + ": JSON ends early (truncated file?)");
    // Python's json module writes NaN / Infinity, which JSON does not have.
    const size_t at = e.byte > 0 ? e.byte - 1 : 0;
    for (const char* tok : {"NaN", "Infinity", "-Infinity"})
      if (text.compare(at, std::strlen(tok), tok) == 0)
        fail(Errc::nonfinite, source + ": a " + tok + " at byte " + std::to_string(at) +
                                  " (not a JSON number: the writer had a non-finite value)");
    fail(Errc::format, source + ": JSON syntax error at byte " + std::to_string(e.byte));
  } catch (const nlohmann::json::out_of_range&) {
    fail(Errc::nonfinite, source + ": a number overflows a double (not finite)");
  } catch (const nlohmann::json::exception& e) {
    fail(Errc::format, source + ": invalid JSON (" + e.what() + ")");
  }
}

// One open, one fstat and a read straight into the string (a take is read
// file by file: tens of thousands of small files, where a stream and a copy
// through a string stream cost as much as the reading).
std::string read_text_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail(Errc::io, "cannot open '" + path + "': " + std::strerror(errno));
  struct Close {
    int fd;
    ~Close() { ::close(fd); }
  } closer{fd};
  struct stat st;
  if (::fstat(fd, &st) != 0) fail(Errc::io, "cannot read '" + path + "'");
  if (S_ISDIR(st.st_mode)) fail(Errc::io, "cannot read '" + path + "': it is a directory");
  std::string text;
  text.resize(st.st_size > 0 ? static_cast<size_t>(st.st_size) : 4096);
  size_t n = 0;
  for (;;) {  // to the end, whatever the size said (a file may grow or be a pipe)
    if (n == text.size()) text.resize(2 * text.size());
    const ssize_t got = ::read(fd, &text[n], text.size() - n);
    if (got < 0) {
      if (errno == EINTR) continue;
      fail(Errc::io, "cannot read '" + path + "'");
    }
    if (got == 0) break;
    n += static_cast<size_t>(got);
  }
  text.resize(n);
  return text;
}

std::vector<Person2D> read_keypoint_file(const std::string& path, int expected_k,
                                         KeypointFormat format) {
  return parse_keypoint_json(read_text_file(path), path, expected_k, format);
}

}  // namespace mvfit::io
