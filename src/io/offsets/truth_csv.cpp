// Ground truth as CSV (truth_io.hpp, docs/offsets.md): optional "# units: mm"
// and "# up: z" lines, a header "frame,joint,x,y,z" or
// "frame,person,joint,x,y,z", then one row per annotated joint. Joints and
// people are numbered in order of first appearance; a joint without a row in
// a frame is not annotated there.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>

#include "core/common/error.hpp"
#include "io/offsets/truth_io.hpp"

namespace mvfit::io {

namespace {

using offsets::Truth;

constexpr int64_t kMaxFrameSpan = 10000000;  // frames between the first and last number

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

double number(const std::string& s, const std::string& where) {
  if (s.empty()) fail(Errc::format, where + " is empty");
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0') fail(Errc::format, where + ": '" + s + "' is not a number");
  if (!std::isfinite(v) || errno == ERANGE) fail(Errc::nonfinite, where + ": '" + s + "' is not finite");
  return v;
}

int64_t integer(const std::string& s, const std::string& where) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || end == s.c_str() || *end != '\0' || errno == ERANGE)
    fail(Errc::format, where + ": '" + s + "' is not a whole frame number");
  return v;
}

struct Row {
  int64_t frame;
  int person, joint;
  double xyz[3];
};

}  // namespace

Truth parse_truth_csv(const std::string& text, const std::string& source) {
  Truth t;
  std::string units = "m";
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  bool header = false, with_person = false;
  std::vector<Row> rows;
  std::map<std::string, int> joint_index;
  std::map<std::tuple<int64_t, int, int>, int> seen;  // (frame, person, joint) -> line
  while (std::getline(in, line)) {
    ++line_no;
    const std::string l = trim(line);
    const std::string at = source + ":" + std::to_string(line_no);
    if (l.empty()) continue;
    if (l[0] == '#') {
      const size_t colon = l.find(':');
      const std::string key = colon == std::string::npos ? "" : trim(l.substr(1, colon - 1));
      const std::string value = colon == std::string::npos ? "" : trim(l.substr(colon + 1));
      if (key == "units") units = value;
      if (key == "up") t.up = value;
      continue;
    }
    const std::vector<std::string> cells = split(l);
    if (!header) {
      if (cells == std::vector<std::string>{"frame", "joint", "x", "y", "z"}) {
        header = true;
      } else if (cells == std::vector<std::string>{"frame", "person", "joint", "x", "y", "z"}) {
        header = with_person = true;
      } else {
        fail(Errc::format, at + ": expected the header \"frame,joint,x,y,z\" or \"frame,person,joint,x,y,z\"");
      }
      continue;
    }
    const size_t want = with_person ? 6 : 5;
    if (cells.size() != want)
      fail(Errc::shape, at + ": " + std::to_string(cells.size()) + " columns, the header has " + std::to_string(want));
    Row r;
    r.frame = integer(cells[0], at + " frame");
    const std::string person = with_person ? cells[1] : "0";
    const std::string& joint = cells[with_person ? 2 : 1];
    if (person.empty() || joint.empty()) fail(Errc::format, at + ": empty person or joint name");
    check_name(person, at + ": the person id");
    check_name(joint, at + ": the joint name");
    r.person = t.find_person(person);
    if (r.person < 0) {
      t.people.push_back(person);
      r.person = static_cast<int>(t.people.size()) - 1;
    }
    auto ji = joint_index.find(joint);
    if (ji == joint_index.end()) {
      ji = joint_index.emplace(joint, static_cast<int>(t.joints.size())).first;
      t.joints.push_back(joint);
    }
    r.joint = ji->second;
    for (int c = 0; c < 3; ++c) r.xyz[c] = number(cells[want - 3 + c], at + " " + "xyz"[c]);
    const auto key = std::make_tuple(r.frame, r.person, r.joint);
    if (auto [it, fresh] = seen.emplace(key, line_no); !fresh)
      fail(Errc::format, at + ": frame " + std::to_string(r.frame) + ", person " + person + ", joint " + joint +
                             " was already given on line " + std::to_string(it->second));
    rows.push_back(r);
  }
  if (!header) fail(Errc::format, source + ": no header line (\"frame,joint,x,y,z\")");
  if (rows.empty()) fail(Errc::nodata, source + ": no data rows after the header");
  const double scale = units_scale(units, source);
  check_up(t.up, source);

  int64_t lo = rows[0].frame, hi = rows[0].frame;
  for (const Row& r : rows) lo = std::min(lo, r.frame), hi = std::max(hi, r.frame);
  // Unsigned: hi - lo of two far-apart int64 numbers overflows a signed difference.
  if (static_cast<uint64_t>(hi) - static_cast<uint64_t>(lo) >= static_cast<uint64_t>(kMaxFrameSpan))
    fail(Errc::format, source + ": frame numbers span " + std::to_string(lo) + ".." + std::to_string(hi) + ", more than " +
                           std::to_string(kMaxFrameSpan) + " frames");
  t.first_frame = lo;
  t.frames.resize(static_cast<size_t>(hi - lo + 1));
  const Eigen::Index J = t.num_joints();
  for (const Row& r : rows) {
    auto& f = t.frames[static_cast<size_t>(r.frame - lo)];
    if (f.size() <= static_cast<size_t>(r.person)) f.resize(static_cast<size_t>(r.person) + 1);
    MatX3& p = f[static_cast<size_t>(r.person)];
    if (p.rows() == 0) p = MatX3::Constant(J, 3, std::numeric_limits<double>::quiet_NaN());
    for (int c = 0; c < 3; ++c) p(r.joint, c) = r.xyz[c] * scale;
  }
  return t;
}

}  // namespace mvfit::io
