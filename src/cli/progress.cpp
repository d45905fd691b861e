#include "progress.hpp"

#include <cstdio>

namespace mvcli {

Progress::Progress(std::string label, long total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

double Progress::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(long done) {
  if (!enabled_ || total_ <= 0) return;
  auto now = std::chrono::steady_clock::now();
  if (drawn_ && done < total_ && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  drawn_ = true;
  double t = elapsed_s();
  double fps = t > 0 ? done / t : 0;
  double eta = fps > 0 ? (total_ - done) / fps : 0;
  const int width = 30;
  int filled = static_cast<int>(width * done / total_);
  char bar[width + 1];
  for (int i = 0; i < width; ++i) bar[i] = i < filled ? '#' : '.';
  bar[width] = 0;
  std::fprintf(stderr, "\r%s [%s] %ld/%ld frames  %.1f frames/s  ETA %.0f s   ", label_.c_str(),
               bar, done, total_, fps, eta);
  std::fflush(stderr);
}

Progress::~Progress() { finish(); }

void Progress::finish() {
  if (enabled_ && drawn_) {
    std::fprintf(stderr, "\r%*s\r", 100, "");
    std::fflush(stderr);
  }
  drawn_ = false;
}

}  // namespace mvcli
