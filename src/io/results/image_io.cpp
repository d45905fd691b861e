#include "io/results/image_io.hpp"

#include <png.h>

#include <cstdio>
#include <memory>

#include "core/common/error.hpp"
#include "io/results/atomic_file.hpp"

// stb_image, compiled here once with internal linkage (no symbol can clash with
// another copy in the process).
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-but-set-variable"
#endif
#include <stb/stb_image.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace mvfit::io {

Image read_image(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) fail(Errc::io, path + ": cannot open image");
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load_from_file(f, &w, &h, &n, 3);
  std::fclose(f);
  if (!data)
    fail(Errc::format, path + ": not a readable PNG or JPEG image (" + stbi_failure_reason() + ")");
  Image img;
  img.width = w;
  img.height = h;
  img.rgb.assign(data, data + static_cast<size_t>(w) * h * 3);
  stbi_image_free(data);
  return img;
}

namespace {

void write_png_file(const std::string& tmp, const Image& img) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(tmp.c_str(), "wb"), &std::fclose);
  if (!f) fail(Errc::io, tmp + ": cannot create");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) fail(Errc::nomem, "libpng: out of memory");
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    fail(Errc::nomem, "libpng: out of memory");
  }
  // libpng reports errors by longjmp; nothing with a destructor lives between
  // here and the writes below except f, which outlives this frame.
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    fail(Errc::io, tmp + ": libpng write failed");
  }
  png_init_io(png, f.get());
  png_set_IHDR(png, info, img.width, img.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < img.height; ++y)
    png_write_row(png, const_cast<png_bytep>(&img.rgb[3 * static_cast<size_t>(y) * img.width]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(f.get()) != 0 || std::ferror(f.get())) fail(Errc::io, tmp + ": write failed");
}

}  // namespace

void write_png(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3)
    fail(Errc::inval, path + ": image has no pixels");
  write_atomically(path, [&](const std::string& tmp) { write_png_file(tmp, image); });
}

}  // namespace mvfit::io
