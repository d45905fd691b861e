// Names as users type them: layout names in any spelling, and "did you mean"
// suggestions (edit distance) for layouts, subcommands and options.
#pragma once

#include <string>
#include <vector>

namespace mvcli {

// Levenshtein distance (insertions, deletions, substitutions), case-sensitive.
size_t edit_distance(const std::string& a, const std::string& b);

// The candidate nearest to word (compared on their keys, below), or "" when
// none is near enough to be a plausible typo (distance > max(2, |key| / 3)).
std::string closest(const std::string& word, const std::vector<std::string>& candidates);

// " (did you mean 'X'?)" for the closest candidate, or "" when none is close.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

// Lower-case letters and digits only: "BODY_25" -> "body25", "Body-25b" -> "body25b".
std::string name_key(const std::string& s);

// The built-in layout a user means (BODY_25 for "body25", "Body_25", "openpose";
// COCO_17 for "coco"; HALPE_26 for "halpe"; ...), or "" when there is none.
// Exact keys first; then the names without their trailing keypoint count when
// that is unambiguous; then a few aliases.
std::string resolve_layout_name(const std::string& user);

// The built-in layout names, in the library's order.
std::vector<std::string> builtin_layout_names();

}  // namespace mvcli
