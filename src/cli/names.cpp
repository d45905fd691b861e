#include "names.hpp"

#include <mvfit/mvfit.h>

#include <algorithm>
#include <cctype>

namespace mvcli {

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string name_key(const std::string& s) {
  std::string k;
  for (char c : s)
    if (std::isalnum(static_cast<unsigned char>(c))) k += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return k;
}

std::string closest(const std::string& word, const std::vector<std::string>& candidates) {
  // Options keep their dashes in the comparison ("--fsp" vs "--fps"); other
  // names compare on their keys, so case and separators do not count.
  auto key = [](const std::string& s) { return s.rfind("-", 0) == 0 ? s : name_key(s); };
  const std::string w = key(word);
  std::string best;
  size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    const std::string k = key(c);
    size_t d = edit_distance(w, k);
    // A prefix of a longer name is as good as a near miss ("tri" -> "triangulate").
    if (w.size() >= 3 && k.compare(0, w.size(), w) == 0) d = std::min<size_t>(d, 1);
    if (d < best_d) best_d = d, best = c;
  }
  const size_t limit = std::max<size_t>(2, w.size() / 3);
  return best_d <= limit ? best : std::string();
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string c = closest(word, candidates);
  return c.empty() ? std::string() : " (did you mean '" + c + "'?)";
}

std::vector<std::string> builtin_layout_names() {
  std::vector<std::string> names;
  for (uint32_t i = 0; mvfit_layout_builtin_name(i); ++i) names.emplace_back(mvfit_layout_builtin_name(i));
  return names;
}

std::string resolve_layout_name(const std::string& user) {
  const std::string u = name_key(user);
  if (u.empty()) return "";
  const std::vector<std::string> names = builtin_layout_names();
  for (const auto& n : names)
    if (name_key(n) == u) return n;
  // "coco" -> COCO_17, "halpe" -> HALPE_26: the name without its keypoint count.
  std::string hit;
  int hits = 0;
  for (const auto& n : names) {
    std::string k = name_key(n);
    while (!k.empty() && std::isdigit(static_cast<unsigned char>(k.back()))) k.pop_back();
    if (k == u) hit = n, ++hits;
  }
  if (hits == 1) return hit;
  // What people call them: OpenPose's default model is BODY_25; COCO-WholeBody
  // (133 keypoints) and OpenPose's body + hands + face under their other names.
  // "halpe" stays HALPE_26 now that HALPE_136 shares its stem.
  static const std::vector<std::pair<std::string, std::vector<std::string>>> aliases = {
      {"openpose", {"body25"}},
      {"halpe", {"halpe26"}},
      {"wholebody", {"cocowholebody133"}},
      {"cocowholebody", {"cocowholebody133"}},
      {"coco133", {"cocowholebody133"}},
      {"halpewholebody", {"halpe136"}},
      {"openposewholebody", {"body25handsface"}},
      {"body25hf", {"body25handsface"}},
      {"body137", {"body25handsface"}}};
  for (const auto& [alias, targets] : aliases)
    if (u == alias)
      for (const auto& n : names)
        if (std::find(targets.begin(), targets.end(), name_key(n)) != targets.end()) return n;
  return "";
}

}  // namespace mvcli
