// The committed default model (data/makehuman/makehuman.npz) compiled into the
// library: the assembler's .incbin copies the file's bytes into .rodata, so the
// default body needs no file at run time. The build passes the file's path and
// its sha256 (so a compiler cache never reuses an object made from an older file)
// and makes this object depend on the file. GCC and Clang on ELF targets.
#include "io/npz/default_model.hpp"

#if !defined(MVFIT_DEFAULT_MODEL_NPZ) || !defined(MVFIT_DEFAULT_MODEL_SHA256)
#error "the build must define MVFIT_DEFAULT_MODEL_NPZ (path) and MVFIT_DEFAULT_MODEL_SHA256"
#endif

__asm__(
    ".pushsection .rodata\n"
    ".balign 64\n"
    ".globl mvfitint_default_npz_begin\n"
    ".hidden mvfitint_default_npz_begin\n"
    "mvfitint_default_npz_begin:\n"
    ".incbin \"" MVFIT_DEFAULT_MODEL_NPZ "\"\n"
    ".globl mvfitint_default_npz_end\n"
    ".hidden mvfitint_default_npz_end\n"
    "mvfitint_default_npz_end:\n"
    ".popsection\n");

extern "C" {
__attribute__((visibility("hidden"))) extern const unsigned char mvfitint_default_npz_begin[];
__attribute__((visibility("hidden"))) extern const unsigned char mvfitint_default_npz_end[];
}

namespace mvfit::io {

std::pair<const void*, size_t> default_model_npz() {
  static_assert(sizeof(MVFIT_DEFAULT_MODEL_SHA256) == 65, "sha256 hex digest");
  return {mvfitint_default_npz_begin,
          static_cast<size_t>(mvfitint_default_npz_end - mvfitint_default_npz_begin)};
}

}  // namespace mvfit::io
