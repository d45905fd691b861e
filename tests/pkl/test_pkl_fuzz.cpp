// The pickle reader on mutated model pickles (white-box, links mvfit_model):
// 30 000 deterministic mutations (bytes overwritten, inserted, deleted, chunks
// duplicated, lengths set to extremes) of make_pickles.py's tiny.pkl and of a
// 4 KB protocol-4 pickle. Every outcome is a model or an mvfit::Error - never
// another exception or a crash (built with MVFIT_SANITIZE=ON this is also an
// AddressSanitizer / UBSan run). argv[1]: the folder make_pickles.py wrote.
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <string>

#include "core/common/error.hpp"  // before cmocka.h, whose fail() is a macro
#include "io/pkl/model_pkl.hpp"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

namespace {

std::string g_dir;

std::string slurp(const std::string& name) {
  std::ifstream f(g_dir + "/" + name, std::ios::binary);
  assert_true(f.good());
  return std::string(std::istreambuf_iterator<char>(f), {});
}

std::string mutate(std::string s, std::mt19937& rng) {
  const char extremes[] = {'\x00', '\x7f', '\x80', '\xff'};
  const int edits = 1 + int(rng() % 4);
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const size_t at = rng() % s.size();
    switch (rng() % 6) {
      case 0: s[at] = char(rng()); break;
      case 1: s[at] = extremes[rng() % 4]; break;
      case 2: s.insert(s.begin() + std::ptrdiff_t(at), char(rng())); break;
      case 3: s.erase(at, 1 + rng() % 8); break;
      case 4: s.insert(at, s.substr(rng() % s.size(), 1 + rng() % 64)); break;
      default:  // a 4-byte length field set to an extreme
        for (size_t k = at; k < at + 4 && k < s.size(); ++k) s[k] = extremes[rng() % 4];
    }
  }
  return s;
}

void fuzz(const std::string& file, int rounds, unsigned seed) {
  const std::string base = slurp(file);
  std::mt19937 rng(seed);
  std::map<int, int> outcomes;  // Errc (0: a model) -> count
  for (int r = 0; r < rounds; ++r) {
    const std::string bytes = mutate(base, rng);
    try {
      mvfit::io::load_model_pkl_buffer(bytes.data(), bytes.size(), "mutant");
      ++outcomes[0];
    } catch (const mvfit::Error& e) {
      ++outcomes[int(e.code())];
    } catch (const std::exception& e) {
      fail_msg("%s round %d: not an mvfit::Error: %s", file.c_str(), r, e.what());
    }
  }
  std::printf("%s, %d mutants:", file.c_str(), rounds);
  for (const auto& kv : outcomes) std::printf(" [%d] %d", kv.first, kv.second);
  std::printf("\n");
  // Most mutants break the pickle (format / truncated); some only touch array
  // data and still load, or fail the model checks.
  assert_true(outcomes[int(mvfit::Errc::format)] > rounds / 4);
  assert_true(outcomes[int(mvfit::Errc::truncated)] > 0);
}

void test_tiny(void**) { fuzz("tiny.pkl", 20000, 15); }
void test_protocol4(void**) { fuzz("tiny_p4.pkl", 10000, 16); }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s FIXTURE_DIR\n", argv[0]);
    return 2;
  }
  g_dir = argv[1];
  const CMUnitTest tests[] = {cmocka_unit_test(test_tiny), cmocka_unit_test(test_protocol4)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
