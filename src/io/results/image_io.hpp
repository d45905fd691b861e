// 8-bit RGB images: read PNG/JPEG (stb_image), write PNG (libpng).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mvfit::io {

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // height x width x 3, row-major, top row first
  uint8_t* at(int x, int y) { return &rgb[3 * (static_cast<size_t>(y) * width + x)]; }
};

// Throws Error(io) if the file cannot be opened, Error(format) if it is not a
// decodable PNG/JPEG; the message names the file.
Image read_image(const std::string& path);

// Atomic PNG write; throws Error(io) naming the file.
void write_png(const std::string& path, const Image& image);

}  // namespace mvfit::io
