// Helpers shared by the calibration readers (not part of the io interface).
#pragma once

#include <string>
#include <vector>

#include "core/camera/camera.hpp"
#include "core/common/error.hpp"
#include "io/calib/calib.hpp"

namespace mvfit::calib::detail {

std::string read_text(const std::string& path);  // Errc::io
void write_text(const std::string& path, const std::string& text);  // Errc::io

// Per-format parsers: cameras in file order, translations in the file's unit;
// *unit_scale receives the format's own scale to metres (0 = metres, checked).
std::vector<Camera> parse_toml(const std::string& text, const std::string& origin, double* unit_scale);
std::vector<Camera> parse_json(const std::string& text, const std::string& origin, double* unit_scale);
std::vector<Camera> parse_qualisys(const std::string& text, const std::string& origin, double* unit_scale);
// intri may hold extrinsics too; extri may be empty (then intri must hold both).
std::vector<Camera> parse_yaml(const std::string& intri, const std::string& intri_origin,
                               const std::string& extri, const std::string& extri_origin,
                               double* unit_scale);
// True if a YAML text holds extrinsic keys (R_, Rot_ or T_) as well.
bool yaml_has_extrinsics(const std::string& text, const std::string& origin);

// Fills the distortion of cam from a list of coefficients (OpenCV: 4, 5, 8, 12
// or 14 values, the latter two only if the extra thin-prism/tilt terms are 0;
// fisheye: 4). Errc::shape naming `what` otherwise.
void set_distortion(Camera& cam, const std::vector<double>& coeffs, bool fisheye,
                    const std::string& what);

// Applies the unit scale and the plausibility check, then builds the rig.
Rig finish(std::vector<Camera> cams, double format_scale, const LoadOptions& options,
           const std::string& origin);

// A size or count read as a number: a whole number in [0, 1e6], else
// Errc::inval naming `what` (casting a larger double to int is undefined).
int whole(double v, const std::string& what);

// "%.17g" formatting, so text round trips are exact.
std::string num(double v);

}  // namespace mvfit::calib::detail
