// A dense symmetric linear solver for Ipopt's small fitting problems, handed to
// Ipopt through the MA27 slot of its solver loader (HSLLoader.h, LSL_setMA27).
//
// Why: the fitter's stages have 72-85 variables and no constraints, so Ipopt's
// linear system is a dense n x n symmetric matrix. Debian's Ipopt only has
// MUMPS, whose fixed cost per call (memory estimates, option parsing, heap
// churn) is ~1 ms, 40 % of a stage, and which is not thread-safe. A dense
// Cholesky solves the same system in ~15 us without global state. When the
// matrix is not positive definite, a Bunch-Kaufman LDL^T (LAPACK dsytrf) gives
// the inertia Ipopt needs for its regularization and still solves the system.
//
// The routines follow MA27's calling convention as Ipopt's Ma27TSolverInterface
// uses it: 1-based triplets (either triangle, duplicates summed), the factor
// kept in the caller's A/IW arrays, INFO(1) status, INFO(15) the number of
// negative eigenvalues, INFO(1) = 3 with INFO(2) = rank when singular.
#pragma once

namespace mvfit::fit {

// Makes the dense solver Ipopt's "ma27", unless a real MA27 is already
// available in this process (then that one is used). Idempotent, thread-safe.
// Returns true when linear_solver=ma27 can be used.
bool install_dense_solver();

// Factorizations done by the dense solver in this process (diagnostics, tests).
long dense_solver_factorizations();

// The MA27-convention entry points (hidden; exposed to the tests).
extern "C" {
void dense_ma27id(int* icntl, double* cntl);
void dense_ma27ad(int* n, int* nz, const int* irn, const int* icn, int* iw, int* liw,
                        int* ikeep, int* iw1, int* nsteps, int* iflag, int* icntl, double* cntl,
                        int* info, double* ops);
void dense_ma27bd(int* n, int* nz, const int* irn, const int* icn, double* a, int* la,
                        int* iw, int* liw, int* ikeep, int* nsteps, int* maxfrt, int* iw1,
                        int* icntl, double* cntl, int* info);
void dense_ma27cd(int* n, double* a, int* la, int* iw, int* liw, double* w, int* maxfrt,
                        double* rhs, int* iw1, int* nsteps, int* icntl, double* cntl);
}

}  // namespace mvfit::fit
