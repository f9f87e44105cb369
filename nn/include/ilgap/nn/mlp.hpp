#pragma once
// Dense feed-forward networks (multi-layer perceptrons) for the walkers'
// neural learners: BC policies and ensembles, the moment-matching
// discriminator and SAC's actor and critics (the paper's experiments
// appendix: 256 x 2, ReLU, orthogonal initialisation).
//
// An Mlp is its shape plus one flat parameter vector, so optimisers, soft
// target updates and weight files treat every network alike. Batches are
// matrices whose columns are samples. Everything is single-threaded and
// deterministic: the same parameters and inputs give the same bits for any
// thread count of the caller. Only src/mlp.cpp knows the dense kernels.

#include <Eigen/Core>
#include <cstdint>
#include <string_view>
#include <vector>

namespace ilgap::nn {

template <class Scalar>
using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
template <class Scalar>
using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

enum class Activation { relu, tanh };
std::string_view activation_name(Activation activation);
Activation parse_activation(std::string_view name);  // "relu", "tanh"; else InputError

// Layer sizes n_0 (inputs), n_1 ... n_{L-1} (hidden, activated), n_L
// (outputs, affine). The flat parameter vector holds W_1, b_1, ..., W_L, b_L,
// each W_l an n_l x n_{l-1} column-major block.
struct MlpShape {
  std::vector<int> sizes;
  Activation activation = Activation::relu;

  int layers() const { return static_cast<int>(sizes.size()) - 1; }
  int inputs() const { return sizes.front(); }
  int outputs() const { return sizes.back(); }
  Eigen::Index parameter_count() const;
  Eigen::Index weight_offset(int layer) const;  // layer = 0 ... layers() - 1
  Eigen::Index bias_offset(int layer) const;
  // InputError unless there are >= 2 sizes, all positive.
  void check() const;
};

// n_0, hidden x depth, n_L.
MlpShape mlp_shape(int inputs, int width, int depth, int outputs,
                   Activation activation = Activation::relu);

template <class Scalar>
struct Mlp {
  MlpShape shape;
  Vector<Scalar> parameters;

  // Orthogonal weights (Saxe et al. 2014: the Q of a Gaussian matrix's QR,
  // signs fixed by R's diagonal) scaled by `gain`, the output layer's by
  // `output_gain`; zero biases.
  static Mlp orthogonal(MlpShape shape, std::uint64_t seed, double gain = 1.0,
                        double output_gain = 1.0);

  Eigen::Map<const Matrix<Scalar>> weight(int layer) const;
  Eigen::Map<Matrix<Scalar>> weight(int layer);
  Eigen::Map<const Vector<Scalar>> bias(int layer) const;
  Eigen::Map<Vector<Scalar>> bias(int layer);

  // outputs x batch from inputs x batch.
  Matrix<Scalar> operator()(const Matrix<Scalar>& inputs) const;
};

// One forward pass's record for backward, and backward's buffers: reuse one
// tape per network and thread so that a training loop allocates nothing.
template <class Scalar>
struct MlpTape {
  std::vector<Matrix<Scalar>> pre;    // a_l = W_l h_{l-1} + b_l, l = 1 ... L
  std::vector<Matrix<Scalar>> post;   // h_0 = x, h_l = sigma(a_l) for hidden l
  std::vector<Matrix<Scalar>> delta;  // backward's dL/da_l
  std::vector<Matrix<Scalar>> extra;  // the gradient penalty's second pass
  const Matrix<Scalar>& output() const { return pre.back(); }
};

// The network's outputs (tape.output()), recording the pass in `tape`.
template <class Scalar>
const Matrix<Scalar>& forward(const Mlp<Scalar>& net, const Matrix<Scalar>& inputs,
                              MlpTape<Scalar>& tape);

// Reverse pass of the tape's forward pass for dL/dy = output_gradient
// (outputs x batch): ADDS dL/dtheta to parameter_gradient (the parameters'
// layout) and, if input_gradient is given, writes dL/dx (inputs x batch).
template <class Scalar>
void backward(const Mlp<Scalar>& net, MlpTape<Scalar>& tape, const Matrix<Scalar>& output_gradient,
              Vector<Scalar>& parameter_gradient, Matrix<Scalar>* input_gradient = nullptr);

// Gradient penalty of a scalar-output network (Gulrajani et al. 2017, with
// the target norm of the paper's table learnerparams):
//   P = (1/B) sum_j (|grad_x f(x_j)|_2 - target)^2
// at the columns x_j of `inputs`, the norm taken as sqrt(|g|^2 + 1e-12) so
// that P is differentiable at g = 0. Returns P, ADDS weight * dP/dtheta to
// parameter_gradient (double backpropagation through the input gradient) and,
// if asked, writes the input gradients grad_x f(x_j) (inputs x batch).
template <class Scalar>
Scalar gradient_penalty(const Mlp<Scalar>& net, const Matrix<Scalar>& inputs, Scalar target,
                        Scalar weight, MlpTape<Scalar>& tape, Vector<Scalar>& parameter_gradient,
                        Matrix<Scalar>* input_gradients = nullptr);

// Multiply-adds (x 2 = floating-point operations) of one forward pass per sample.
double forward_flops_per_sample(const MlpShape& shape);

extern template struct Mlp<float>;
extern template struct Mlp<double>;

}  // namespace ilgap::nn
