// All-or-nothing output folders. Outputs are written into a hidden temporary
// folder beside --out (same filesystem, so the final rename is atomic) and
// renamed to --out at the end; on failure or interruption the temporary folder
// is removed, so a failed run leaves nothing behind.
#pragma once

#include <string>

namespace mvcli {

class OutputDir {
 public:
  // Checks that out's parent exists and is writable and that out is absent or
  // an empty folder (or force), then creates the temporary folder. Exit kOutput.
  OutputDir(const std::string& out, bool force);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  // Path of rel inside the temporary folder; creates its parent folders.
  std::string file(const std::string& rel) const;
  const std::string& final_path() const { return out_; }
  // Removes everything written so far (a run started over). Exit kOutput.
  void clear();
  // Moves everything into place. Exit kOutput on failure (temp folder removed).
  void commit();

 private:
  std::string out_, tmp_;
  bool force_ = false, committed_ = false;
};

}  // namespace mvcli
