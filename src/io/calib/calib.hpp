// Camera calibration files: readers detected by content, writers for TOML, YAML
// and JSON (docs/calibration.md describes every format and its conventions).
// All readers return metres; errors are mvfit::Error with the file, camera and
// key in the message (Errc::io, format, truncated, missing, shape, nonfinite,
// inval, units).
#pragma once

#include <string>

#include "core/camera/rig.hpp"

namespace mvfit::calib {

enum class Format : int { autodetect = 0, toml = 1, yaml = 2, qualisys = 3, json = 4 };

struct LoadOptions {
  Format format = Format::autodetect;
  // 0: the format's own unit (Qualisys mm, JSON "units", else metres with a
  // plausibility check: a camera > 100 m from the origin is Errc::units).
  // > 0: translations are multiplied by this, no check.
  double units_to_metres = 0;
};

// Format of a file's text, by content. Errc::format if empty or unrecognised.
Format detect(const std::string& text, const std::string& origin);

// Parses text already in memory (origin names it in messages). For YAML, text
// must hold intrinsics and extrinsics together (see load_yaml_pair otherwise).
Rig parse(const std::string& text, const std::string& origin, const LoadOptions& options);

// Reads a file. A YAML file holding only intrinsics is paired with the
// extri.yml (or extri.yaml) in the same folder.
Rig load(const std::string& path, const LoadOptions& options = {});
Rig load_yaml_pair(const std::string& intri_path, const std::string& extri_path,
                   const LoadOptions& options = {});

// Writers (Errc::inval for Format::qualisys / autodetect).
std::string write_toml(const Rig& rig);
std::string write_json(const Rig& rig);
enum class YamlPart { both, intrinsics, extrinsics };
std::string write_yaml(const Rig& rig, YamlPart part = YamlPart::both);

// Writes to a file; Format::autodetect picks by extension. Errc::io on failure.
void save(const Rig& rig, const std::string& path, Format format = Format::autodetect);
void save_yaml_pair(const Rig& rig, const std::string& intri_path, const std::string& extri_path);

}  // namespace mvfit::calib
