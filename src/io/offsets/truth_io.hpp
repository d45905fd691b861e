// Ground-truth files (docs/offsets.md): JSON as Shelf's ground_truth.json
// ({"joints": [...], "units": "m", "up": "z", "frames": [{"<id>": [[x, y, z],
// ...]}]}) and CSV (frame, [person,] joint, x, y, z). Every malformed input
// throws mvfit::Error naming the file and the spot: io (cannot read), format
// (syntax, structure, duplicates), truncated, missing (a required key),
// shape (wrong row or column counts), nonfinite, units, nodata (no frame, or
// nobody annotated anywhere).
#pragma once

#include <string>

#include "core/offsets/truth.hpp"

namespace mvfit::io {

enum class TruthFormat : int { automatic = 0, json = 1, csv = 2 };

offsets::Truth parse_truth_json(const std::string& text, const std::string& source);
offsets::Truth parse_truth_csv(const std::string& text, const std::string& source);
// automatic: by extension (.json / .csv, case-insensitive), else Errc::format.
offsets::Truth read_truth(const std::string& path, TruthFormat format);

// Metres per unit for "m", "cm", "mm"; Errc::units naming `where` otherwise.
double units_scale(const std::string& units, const std::string& where);
// Accepts "", "x", "y", "z" with an optional sign; Errc::format otherwise.
void check_up(const std::string& up, const std::string& where);
// Errc::format if a joint name or person id holds a NUL byte ("\u0000" in
// JSON): the C API hands names out as C strings, so it could not name it.
void check_name(const std::string& name, const std::string& where);
// Errc::nodata unless someone is annotated in some frame.
void check_truth_has_data(const offsets::Truth& t, const std::string& source);

}  // namespace mvfit::io
