// Shared code of the file-reader fuzz suites (tests/fuzz/test_fuzz_*.cpp):
// deterministic mutations of small valid files, tiny .npy/.npz writers for the
// seeds, and the per-case check of the C API's contract. Each suite calls a
// public loader on every mutant; the loader must return MVFIT_OK (and the
// object must answer a few queries) or an error code with a non-empty message
// from mvfit_error_last() - never crash, throw, leak (LeakSanitizer in the
// MVFIT_SANITIZE build), trip a sanitizer or take seconds on a small file.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace fuzz {

// Whole file as bytes / bytes to a file (a test failure if impossible).
std::string slurp(const std::string& path);
void spit(const std::string& path, const std::string& bytes);

// One mutant of s: 1-4 edits, each one of: a byte overwritten (random or an
// extreme 00/7f/80/ff), inserted, a run deleted, a chunk duplicated, a 4-byte
// field set to extremes; and, for text, a number replaced by NaN / inf / 1e308 /
// -0 / huge or negative integers, a string emptied or made huge (64 KB) or
// invalid UTF-8, a value replaced by one of another type, a value wrapped in
// deep nesting (up to 100 000 levels), a line duplicated or dropped. `hot`
// (optional) lists [begin, end) byte ranges where 3 edits in 4 land (headers).
class Mutator {
 public:
  // MVFIT_FUZZ_SEED=N (default 0) shifts every seed: other mutants, for exploring
  // beyond the committed (deterministic) run.
  Mutator(unsigned seed, bool text);
  std::string operator()(std::string s, const std::vector<std::pair<size_t, size_t>>& hot = {});
  std::mt19937& rng() { return rng_; }

 private:
  size_t pick(const std::string& s, const std::vector<std::pair<size_t, size_t>>& hot);
  void byte_edit(std::string& s, size_t at);
  bool text_edit(std::string& s, size_t at, bool semantic);
  std::mt19937 rng_;
  bool text_;
};

// s cut to every length 0, step, 2 step, ... < s.size().
std::vector<std::string> truncations(const std::string& s, size_t step);

// ---- seeds: .npy members and a zip writer (stored or deflated members) ----
std::string npy(const std::string& descr, const std::vector<int64_t>& shape,
                const std::string& data, bool fortran = false);
std::string npy_f8(const std::vector<int64_t>& shape, const std::vector<double>& v);
std::string npy_f4(const std::vector<int64_t>& shape, const std::vector<double>& v);
std::string npy_i8(const std::vector<int64_t>& shape, const std::vector<int64_t>& v);
std::string npy_u4(const std::vector<int64_t>& shape, const std::vector<int64_t>& v);
std::string npy_str(const std::vector<std::string>& v);  // '<U' array of ASCII strings
// The .npy member m with one header change that keeps the header well formed:
// another dtype (odd ones included), a dimension changed (+-1, 0, -1, 2^31,
// 2^62, 2^63 - 1), a dimension added or dropped, the order flipped, or its data
// a few bytes short or long.
std::string npy_reshape(const std::string& m, std::mt19937& rng);
using Members = std::vector<std::pair<std::string, std::string>>;  // name, bytes
std::string zip(const Members& members, bool compress);
// [begin, end) of every zip header (local, central, end of directory) and .npy
// header of a zip written by zip(): where structural damage is interesting.
std::vector<std::pair<size_t, size_t>> zip_hot(const std::string& z);

// ---- the per-case contract ----
// Outcomes of a suite part: error code (0 = success) -> count, and the slowest case.
struct Tally {
  explicit Tally(std::string n) : name(std::move(n)) {}
  std::string name;
  std::map<int, int> codes;
  int cases = 0;
  double slowest_s = 0;
  size_t slowest_size = 0;
  void print() const;
  int count(int code) const;
};

// Writes bytes to path and runs call(path), which returns the loader's code
// after it has used (on 0) and freed what it loaded. Fails the test, keeping
// the input as <name>-<case>.failing in the working folder, unless the code is
// 0 or an error other than MVFIT_EINTERNAL (an exception the reader did not
// expect) equal to mvfit_error_last()->code with a non-empty message; and when
// the case takes longer than 2 s + 2 s per MB (a small file must not take
// seconds even under the sanitizers).
void run_case(Tally& tally, const std::string& path, const std::string& bytes,
              const std::function<int(const std::string&)>& call);

// The suite's scratch folder (made once, removed at exit unless MVFIT_FUZZ_KEEP is set).
const std::string& scratch();

}  // namespace fuzz
