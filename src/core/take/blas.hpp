// The few BLAS/LAPACK routines the take's block factorization calls, by their
// Fortran names (OpenBLAS, linked explicitly: CMakeLists.txt). Column-major,
// Fortran calling convention; the trailing size_t arguments are the hidden
// lengths of the one-character option strings, which gfortran's ABI passes.
#pragma once

#include <cstddef>

extern "C" {
void dgemm_(const char* ta, const char* tb, const int* m, const int* n, const int* k, const double* alpha,
            const double* a, const int* lda, const double* b, const int* ldb, const double* beta, double* c,
            const int* ldc, size_t, size_t);
void dsyrk_(const char* uplo, const char* trans, const int* n, const int* k, const double* alpha, const double* a,
            const int* lda, const double* beta, double* c, const int* ldc, size_t, size_t);
void dtrsm_(const char* side, const char* uplo, const char* ta, const char* diag, const int* m, const int* n,
            const double* alpha, const double* a, const int* lda, double* b, const int* ldb, size_t, size_t, size_t,
            size_t);
void dtrmm_(const char* side, const char* uplo, const char* ta, const char* diag, const int* m, const int* n,
            const double* alpha, const double* a, const int* lda, double* b, const int* ldb, size_t, size_t, size_t,
            size_t);
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info, size_t);
void dlauum_(const char* uplo, const int* n, double* a, const int* lda, int* info, size_t);
}

namespace mvfit::take::blas {

// C (r x c) -= A (r x k) B^T (c x k)
inline void gemm_nt_sub(int r, int c, int k, const double* a, int lda, const double* b, int ldb, double* cm,
                        int ldc) {
  const double minus = -1.0, one = 1.0;
  dgemm_("N", "T", &r, &c, &k, &minus, a, &lda, b, &ldb, &one, cm, &ldc, 1, 1);
}

// lower(C) (n x n) -= A (n x k) A^T
inline void syrk_sub(int n, int k, const double* a, int lda, double* cm, int ldc) {
  const double minus = -1.0, one = 1.0;
  dsyrk_("L", "N", &n, &k, &minus, a, &lda, &one, cm, &ldc, 1, 1);
}

// B (r x n) := B L^-T for the lower triangular L (n x n)
inline void trsm_right_lt(int r, int n, const double* l, int ldl, double* b, int ldb) {
  const double one = 1.0;
  dtrsm_("R", "L", "T", "N", &r, &n, &one, l, &ldl, b, &ldb, 1, 1, 1, 1);
}

// B (n x c) := U B for the upper triangular U (n x n; its lower part unread)
inline void trmm_left_un(int n, int c, const double* u, int ldu, double* b, int ldb) {
  const double one = 1.0;
  dtrmm_("L", "U", "N", "N", &n, &c, &one, u, &ldu, b, &ldb, 1, 1, 1, 1);
}

// upper(A) := U U^T for the upper triangular U held in A (n x n); LAPACK's info.
inline int lauum_upper(int n, double* a, int lda) {
  int info = 0;
  dlauum_("U", &n, a, &lda, &info, 1);
  return info;
}

// In-place lower Cholesky of the lower triangle of A (n x n); LAPACK's info.
inline int potrf_lower(int n, double* a, int lda) {
  int info = 0;
  dpotrf_("L", &n, a, &lda, &info, 1);
  return info;
}

}  // namespace mvfit::take::blas
