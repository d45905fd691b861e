// Frame discovery and multi-camera sequence reading (see keypoint_folders.hpp).
#include "io/keypoints/keypoint_folders.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <cstdint>
#include <map>

#include "core/common/error.hpp"

namespace mvfit::io {

namespace fs = std::filesystem;

namespace {

bool is_json(const fs::directory_entry& e) {
  std::error_code ec;
  if (!e.is_regular_file(ec)) return false;
  std::string ext = e.path().extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".json";
}

std::string folder_name(const std::string& dir) {
  fs::path p = fs::path(dir).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();  // "cam01_json/"
  return p.filename().string();
}

}  // namespace

long frame_number_of(const std::string& file_name) {
  std::string stem = file_name;
  if (stem.size() > 5) {
    std::string tail = stem.substr(stem.size() - 5);
    std::transform(tail.begin(), tail.end(), tail.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (tail == ".json") stem.resize(stem.size() - 5);
  }
  size_t end = stem.size();
  while (end > 0 && !std::isdigit(static_cast<unsigned char>(stem[end - 1]))) --end;
  if (end == 0) return -1;
  size_t begin = end;
  while (begin > 0 && std::isdigit(static_cast<unsigned char>(stem[begin - 1]))) --begin;
  // Cap the digit count so a freak name cannot overflow; 18 digits fit a long.
  if (end - begin > 18) begin = end - 18;
  return std::stol(stem.substr(begin, end - begin));
}

std::vector<std::pair<long, std::string>> discover_frames(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) fail(Errc::io, "'" + dir + "' is not a readable folder");
  // A vector sorted once, not a map: a long take's listing is tens of
  // thousands of files (KeypointIndex keeps only their names).
  std::vector<std::pair<long, std::string>> frames;
  fs::directory_iterator it(dir, ec);
  if (ec) fail(Errc::io, "cannot list '" + dir + "': " + ec.message());
  for (const auto& e : it) {
    if (!is_json(e)) continue;
    const std::string name = e.path().filename().string();
    const long n = frame_number_of(name);
    if (n < 0) fail(Errc::format, "'" + e.path().string() + "': no frame number in the file name");
    frames.emplace_back(n, e.path().string());
  }
  if (frames.empty()) fail(Errc::nodata, "'" + dir + "' holds no .json keypoint file");
  std::sort(frames.begin(), frames.end());
  for (size_t i = 1; i < frames.size(); ++i)
    if (frames[i].first == frames[i - 1].first)
      fail(Errc::format, "'" + dir + "': files '" + fs::path(frames[i - 1].second).filename().string() + "' and '" +
                             fs::path(frames[i].second).filename().string() + "' have the same frame number " +
                             std::to_string(frames[i].first));
  return frames;
}

std::vector<std::string> discover_camera_dirs(const std::string& root) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) fail(Errc::io, "'" + root + "' is not a readable folder");
  std::vector<std::string> dirs;
  fs::directory_iterator it(root, ec);
  if (ec) fail(Errc::io, "cannot list '" + root + "': " + ec.message());
  for (const auto& e : it) {
    if (!e.is_directory(ec)) continue;
    fs::directory_iterator sub(e.path(), ec);
    if (ec) continue;
    for (const auto& f : sub)
      if (is_json(f)) {
        dirs.push_back(e.path().string());
        break;
      }
  }
  if (dirs.empty())
    fail(Errc::nodata, "'" + root + "' has no sub-folder holding .json keypoint files");
  std::sort(dirs.begin(), dirs.end());
  return dirs;
}

namespace {
constexpr uint32_t kNone = UINT32_MAX;
}

KeypointIndex::KeypointIndex(const std::vector<std::string>& dirs, int expected_k, KeypointFormat format)
    : dirs_(dirs), k_(expected_k), format_(format) {
  if (dirs.empty()) fail(Errc::inval, "no camera folder given");
  // Camera by camera, only its file names kept (one listing alive at a time):
  // the index of a long take costs its names, not their paths.
  std::vector<std::vector<std::pair<long, uint32_t>>> files(dirs.size());  // (frame number, offset in names_)
  names_.resize(dirs.size());
  for (size_t v = 0; v < dirs.size(); ++v) {
    cameras_.push_back(folder_name(dirs[v]));
    for (const auto& [n, path] : discover_frames(dirs[v])) {
      if (names_[v].size() >= kNone - 4096) fail(Errc::inval, "'" + dirs[v] + "': too many keypoint files");
      files[v].emplace_back(n, static_cast<uint32_t>(names_[v].size()));
      names_[v] += fs::path(path).filename().string();
      names_[v] += '\0';
    }
    names_[v].shrink_to_fit();
  }
  // The union of the frame numbers of all cameras (each list is sorted).
  for (const auto& f : files)
    for (const auto& [n, o] : f) frame_numbers_.push_back(n);
  std::sort(frame_numbers_.begin(), frame_numbers_.end());
  frame_numbers_.erase(std::unique(frame_numbers_.begin(), frame_numbers_.end()), frame_numbers_.end());
  frame_numbers_.shrink_to_fit();
  offset_.assign(dirs.size(), std::vector<uint32_t>(frame_numbers_.size(), kNone));
  for (size_t v = 0; v < dirs.size(); ++v) {
    size_t i = 0;
    for (const auto& [n, o] : files[v]) {
      while (frame_numbers_[i] != n) ++i;
      offset_[v][i] = o;
    }
  }
  // K from the first person, camera by camera, as read_keypoint_folders does.
  for (size_t v = 0; v < dirs.size() && k_ <= 0; ++v)
    for (size_t f = 0; f < frame_numbers_.size() && k_ <= 0; ++f) {
      const std::string p = path(f, v);
      if (p.empty()) continue;
      const std::vector<Person2D> people = read_keypoint_file(p, 0, format_);
      if (!people.empty()) k_ = static_cast<int>(people[0].keypoints.size() / 3);
    }
  if (k_ <= 0) fail(Errc::nodata, "no person detected in any keypoint file");
}

std::string KeypointIndex::path(size_t frame, size_t view) const {
  const uint32_t o = offset_[view][frame];
  if (o == kNone) return "";
  return (fs::path(dirs_[view]) / (names_[view].c_str() + o)).string();
}

KeypointSequence KeypointIndex::read(size_t first, size_t count) const {
  if (first > num_frames() || count > num_frames() - first)
    fail(Errc::inval, "frames " + std::to_string(first) + " + " + std::to_string(count) + " out of range (" +
                          std::to_string(num_frames()) + " frames)");
  KeypointSequence seq;
  seq.cameras = cameras_;
  seq.num_keypoints = k_;
  seq.frame_numbers.assign(frame_numbers_.begin() + static_cast<std::ptrdiff_t>(first),
                           frame_numbers_.begin() + static_cast<std::ptrdiff_t>(first + count));
  seq.people.assign(count, std::vector<ViewPeople>(dirs_.size()));
  for (size_t f = 0; f < count; ++f)
    for (size_t v = 0; v < dirs_.size(); ++v) {
      const std::string p = path(first + f, v);
      if (!p.empty()) seq.people[f][v] = read_keypoint_file(p, k_, format_);
    }
  return seq;
}

KeypointSequence read_keypoint_folders(const std::vector<std::string>& dirs, int expected_k,
                                       KeypointFormat format) {
  const KeypointIndex index(dirs, expected_k, format);
  return index.read(0, index.num_frames());
}

}  // namespace mvfit::io
