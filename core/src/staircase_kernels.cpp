// Compiled as is for the baseline ISA, and again per extended ISA with
// ILGAP_KERNEL_NAMESPACE (avx2, avx512) and that ISA's flags
// (core/CMakeLists.txt). The macro also renames Eigen's namespace in the
// copy, so its instantiations of Eigen's templates are distinct symbols that
// no baseline caller can be linked against.
#ifdef ILGAP_KERNEL_NAMESPACE
#define ILGAP_PASTE(a, b) a##b
#define ILGAP_EIGEN_NAMESPACE(isa) ILGAP_PASTE(ilgap_eigen_, isa)
#define Eigen ILGAP_EIGEN_NAMESPACE(ILGAP_KERNEL_NAMESPACE)
#define ILGAP_STRING(a) #a
#define ILGAP_ISA_NAME(isa) ILGAP_STRING(isa)
#else
#define ILGAP_KERNEL_NAMESPACE generic
#define ILGAP_BASELINE_KERNELS
#endif

#include <Eigen/Dense>

#include "staircase_kernels.hpp"

namespace ilgap::staircase::ILGAP_KERNEL_NAMESPACE {
namespace {

using Block = Eigen::Map<Eigen::MatrixXd>;
using ConstBlock = Eigen::Map<const Eigen::MatrixXd>;

void schur_update(int size, const double* previous, double* coupling, double* block) {
  Block c(coupling, size, size), m(block, size, size);
  const ConstBlock l(previous, size, size);
  l.triangularView<Eigen::Lower>().transpose().solveInPlace<Eigen::OnTheRight>(c);
  m.selfadjointView<Eigen::Lower>().rankUpdate(c, -1.0);
}

void gram_update(int size, int rows, const double* g, double* block) {
  Block m(block, size, size);
  const Eigen::Map<const Eigen::MatrixXd> factor(g, rows, size);
  m.selfadjointView<Eigen::Lower>().rankUpdate(factor.transpose());
}

bool cholesky(int size, double* block) {
  Block m(block, size, size);
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(m);
  return llt.info() == Eigen::Success;
}

using Vector = Eigen::Map<Eigen::VectorXd>;
using ConstVector = Eigen::Map<const Eigen::VectorXd>;

void forward(int size, const double* lower, const double* coupling, const double* previous,
             double* x) {
  Vector v(x, size);
  if (previous) v.noalias() -= ConstBlock(coupling, size, size) * ConstVector(previous, size);
  ConstBlock(lower, size, size).triangularView<Eigen::Lower>().solveInPlace(v);
}

void backward(int size, const double* lower, const double* coupling, const double* next,
              double* x) {
  Vector v(x, size);
  if (next) v.noalias() -= ConstBlock(coupling, size, size).transpose() * ConstVector(next, size);
  const ConstBlock l(lower, size, size);
  l.triangularView<Eigen::Lower>().transpose().solveInPlace(v);
}

}  // namespace

#ifdef ILGAP_BASELINE_KERNELS
const BlockKernels kernels{schur_update, gram_update, cholesky, forward, backward, "baseline"};
#else
const BlockKernels kernels{schur_update, gram_update, cholesky,
                           forward,      backward,    ILGAP_ISA_NAME(ILGAP_KERNEL_NAMESPACE)};
#endif

}  // namespace ilgap::staircase::ILGAP_KERNEL_NAMESPACE

#ifdef ILGAP_BASELINE_KERNELS
#include <fmt/format.h>

#include "ilgap/errors.hpp"

namespace ilgap::staircase {

const BlockKernels& staircase_kernels(std::string_view isa) {
#ifdef ILGAP_HAVE_ISA_KERNELS
  const bool has_avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
  const bool has_avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  const bool has_avx512 = false, has_avx2 = false;
#endif
  if (isa.empty()) isa = has_avx512 ? "avx512" : has_avx2 ? "avx2" : "baseline";
  if (isa == "baseline") return generic::kernels;
  if ((isa == "avx2" && !has_avx2) || (isa == "avx512" && !has_avx512))
    throw InputError(
        fmt::format("staircase IPM: kernels '{}' need an instruction set this CPU "
                    "or build lacks (baseline always runs)",
                    isa));
#ifdef ILGAP_HAVE_ISA_KERNELS
  if (isa == "avx2") return avx2::kernels;
  if (isa == "avx512") return avx512::kernels;
#endif
  throw InputError(
      fmt::format("staircase IPM: unknown kernels '{}' (baseline, avx2, avx512 or empty)", isa));
}

}  // namespace ilgap::staircase
#endif
