#pragma once
// The dense block operations of the staircase IPM's block Cholesky
// factorisation, on column-major S x S blocks. They are most of its work
// (H·S³ flops per iteration), so staircase_kernels.cpp is compiled for the
// baseline ISA and, on x86-64, again for AVX2 + FMA and for AVX-512, each in
// its own copy of Eigen's namespace; staircase_kernels() picks the widest
// this CPU runs.
// Only raw pointers cross this interface, so neither copy's Eigen types or
// template instantiations meet the other's.

#include <string_view>

namespace ilgap::staircase {

struct BlockKernels {
  // coupling ← coupling · L^{−T} for the lower-triangular L = `previous`,
  // then the lower triangle of block ← block − coupling · couplingᵀ.
  void (*schur_update)(int size, const double* previous, double* coupling, double* block);
  // The lower triangle of block ← block + gᵀ g for the column-major
  // rows x size matrix g (the next step's P_tᵀ Θ_t P_t, when P_t is dense
  // enough that a product beats the per-cell outer products).
  void (*gram_update)(int size, int rows, const double* g, double* block);
  // In-place Cholesky of block's lower triangle; false if it is not
  // numerically positive definite.
  bool (*cholesky)(int size, double* block);
  // One step of the block forward substitution, x ← L^{−1}(x − C·previous)
  // (C = coupling; no product when previous is null), and of the backward
  // one, x ← L^{−T}(x − Cᵀ·next) (C the next step's coupling, or none).
  void (*forward)(int size, const double* lower, const double* coupling, const double* previous,
                  double* x);
  void (*backward)(int size, const double* lower, const double* coupling, const double* next,
                   double* x);
  const char* isa;  // "baseline", "avx2" or "avx512"
};

namespace generic {
extern const BlockKernels kernels;
}
namespace avx2 {
extern const BlockKernels kernels;
}
namespace avx512 {
extern const BlockKernels kernels;
}

// The kernels for `isa` ("baseline", "avx2", "avx512"), or the widest this
// CPU runs for "". Throws InputError for an unknown ISA or one this CPU (or
// this build) lacks.
const BlockKernels& staircase_kernels(std::string_view isa);

}  // namespace ilgap::staircase
