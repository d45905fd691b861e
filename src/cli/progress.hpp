// A one-line progress bar on stderr when it is a terminal (frames/s and ETA);
// silent otherwise, so logs and pipes stay clean.
#pragma once

#include <chrono>
#include <string>

namespace mvcli {

class Progress {
 public:
  Progress(std::string label, long total, bool enabled);
  ~Progress();             // finish(): no bar is left on screen whatever ends the run
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  void update(long done);  // redraws at most every 100 ms
  void finish();           // clears the line (once)
  double elapsed_s() const;

 private:
  std::string label_;
  long total_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_, last_;
  bool drawn_ = false;
};

}  // namespace mvcli
