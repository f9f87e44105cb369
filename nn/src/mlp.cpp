// The dense kernels of every network: forward and reverse passes on Eigen
// matrices (column = sample), hand-derived. docs/performance.md compares
// this with LibTorch and with a plain GEMM of the same FLOPs.
#include "ilgap/nn/mlp.hpp"

#include <Eigen/QR>
#include <cmath>
#include <random>
#include <string>

#include "ilgap/errors.hpp"
#include "ilgap/rng.hpp"

namespace ilgap::nn {

std::string_view activation_name(Activation activation) {
  return activation == Activation::relu ? "relu" : "tanh";
}

Activation parse_activation(std::string_view name) {
  if (name == "relu") return Activation::relu;
  if (name == "tanh") return Activation::tanh;
  throw InputError("activation \"" + std::string(name) + "\" (expected relu or tanh)");
}

void MlpShape::check() const {
  if (sizes.size() < 2) throw InputError("a network needs at least an input and an output size");
  for (const int n : sizes)
    if (n < 1) throw InputError("network layer size " + std::to_string(n) + " (need >= 1)");
}

Eigen::Index MlpShape::weight_offset(int layer) const {
  Eigen::Index offset = 0;
  for (int l = 0; l < layer; ++l)
    offset += static_cast<Eigen::Index>(sizes[l + 1]) * (sizes[l] + 1);
  return offset;
}

Eigen::Index MlpShape::bias_offset(int layer) const {
  return weight_offset(layer) + static_cast<Eigen::Index>(sizes[layer + 1]) * sizes[layer];
}

Eigen::Index MlpShape::parameter_count() const { return weight_offset(layers()); }

MlpShape mlp_shape(int inputs, int width, int depth, int outputs, Activation activation) {
  MlpShape shape{{inputs}, activation};
  for (int i = 0; i < depth; ++i) shape.sizes.push_back(width);
  shape.sizes.push_back(outputs);
  shape.check();
  return shape;
}

double forward_flops_per_sample(const MlpShape& shape) {
  double flops = 0;
  for (int l = 0; l < shape.layers(); ++l) flops += 2.0 * shape.sizes[l] * shape.sizes[l + 1];
  return flops;
}

template <class Scalar>
Mlp<Scalar> Mlp<Scalar>::orthogonal(MlpShape shape, std::uint64_t seed, double gain,
                                    double output_gain) {
  shape.check();
  Mlp net{shape, Vector<Scalar>::Zero(shape.parameter_count())};
  Rng rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int l = 0; l < shape.layers(); ++l) {
    const int rows = shape.sizes[l + 1], cols = shape.sizes[l];
    // QR of a tall Gaussian matrix: Q's columns are orthonormal; for a wide
    // layer the transpose gives orthonormal rows.
    const bool tall = rows >= cols;
    Eigen::MatrixXd g(tall ? rows : cols, tall ? cols : rows);
    for (Eigen::Index i = 0; i < g.size(); ++i) g.data()[i] = gauss(rng);
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(g);
    Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(g.rows(), g.cols());
    const Eigen::MatrixXd r =
        qr.matrixQR().topRows(g.cols()).template triangularView<Eigen::Upper>();
    for (Eigen::Index j = 0; j < q.cols(); ++j)
      if (r(j, j) < 0) q.col(j) = -q.col(j);
    const double scale = l + 1 == shape.layers() ? output_gain : gain;
    net.weight(l) = (scale * (tall ? q : Eigen::MatrixXd(q.transpose()))).template cast<Scalar>();
  }
  return net;
}

template <class Scalar>
Eigen::Map<const Matrix<Scalar>> Mlp<Scalar>::weight(int layer) const {
  return {parameters.data() + shape.weight_offset(layer), shape.sizes[layer + 1],
          shape.sizes[layer]};
}
template <class Scalar>
Eigen::Map<Matrix<Scalar>> Mlp<Scalar>::weight(int layer) {
  return {parameters.data() + shape.weight_offset(layer), shape.sizes[layer + 1],
          shape.sizes[layer]};
}
template <class Scalar>
Eigen::Map<const Vector<Scalar>> Mlp<Scalar>::bias(int layer) const {
  return {parameters.data() + shape.bias_offset(layer), shape.sizes[layer + 1]};
}
template <class Scalar>
Eigen::Map<Vector<Scalar>> Mlp<Scalar>::bias(int layer) {
  return {parameters.data() + shape.bias_offset(layer), shape.sizes[layer + 1]};
}

template <class Scalar>
Matrix<Scalar> Mlp<Scalar>::operator()(const Matrix<Scalar>& inputs) const {
  MlpTape<Scalar> tape;
  return forward(*this, inputs, tape);
}

namespace {

template <class Scalar>
void check_input(const MlpShape& shape, Eigen::Index rows) {
  if (rows != shape.inputs())
    throw InputError("network input has " + std::to_string(rows) + " rows, the network takes " +
                     std::to_string(shape.inputs()));
}

// sigma'(a) from a = pre and h = sigma(a) = post.
template <class Scalar>
auto derivative(Activation activation, const Matrix<Scalar>& pre, const Matrix<Scalar>& post) {
  return activation == Activation::relu ? (pre.array() > Scalar(0)).template cast<Scalar>().eval()
                                        : (Scalar(1) - post.array().square()).eval();
}

}  // namespace

template <class Scalar>
const Matrix<Scalar>& forward(const Mlp<Scalar>& net, const Matrix<Scalar>& inputs,
                              MlpTape<Scalar>& tape) {
  check_input<Scalar>(net.shape, inputs.rows());
  const int layers = net.shape.layers();
  tape.pre.resize(static_cast<std::size_t>(layers));
  tape.post.resize(static_cast<std::size_t>(layers));
  tape.post[0] = inputs;
  for (int l = 0; l < layers; ++l) {
    auto& a = tape.pre[static_cast<std::size_t>(l)];
    a.resize(net.shape.sizes[l + 1], inputs.cols());
    a.noalias() = net.weight(l) * tape.post[static_cast<std::size_t>(l)];
    a.colwise() += net.bias(l);
    if (l + 1 < layers) {
      auto& h = tape.post[static_cast<std::size_t>(l + 1)];
      if (net.shape.activation == Activation::relu)
        h = a.cwiseMax(Scalar(0));
      else
        h = a.array().tanh().matrix();
    }
  }
  return tape.pre.back();
}

template <class Scalar>
void backward(const Mlp<Scalar>& net, MlpTape<Scalar>& tape, const Matrix<Scalar>& output_gradient,
              Vector<Scalar>& parameter_gradient, Matrix<Scalar>* input_gradient) {
  const int layers = net.shape.layers();
  if (output_gradient.rows() != net.shape.outputs() ||
      output_gradient.cols() != tape.post[0].cols())
    throw InputError("backward: the output gradient's shape differs from the forward pass's");
  tape.delta.resize(static_cast<std::size_t>(layers));
  tape.delta.back() = output_gradient;
  for (int l = layers - 1; l >= 0; --l) {
    const auto& d = tape.delta[static_cast<std::size_t>(l)];
    Eigen::Map<Matrix<Scalar>> gw(parameter_gradient.data() + net.shape.weight_offset(l),
                                  net.shape.sizes[l + 1], net.shape.sizes[l]);
    gw.noalias() += d * tape.post[static_cast<std::size_t>(l)].transpose();
    Eigen::Map<Vector<Scalar>> gb(parameter_gradient.data() + net.shape.bias_offset(l),
                                  net.shape.sizes[l + 1]);
    gb += d.rowwise().sum();
    if (l > 0) {
      auto& below = tape.delta[static_cast<std::size_t>(l - 1)];
      below.noalias() = net.weight(l).transpose() * d;
      below.array() *=
          derivative<Scalar>(net.shape.activation, tape.pre[static_cast<std::size_t>(l - 1)],
                             tape.post[static_cast<std::size_t>(l)])
              .array();
    } else if (input_gradient) {
      input_gradient->noalias() = net.weight(0).transpose() * d;
    }
  }
}

template <class Scalar>
Scalar gradient_penalty(const Mlp<Scalar>& net, const Matrix<Scalar>& inputs, Scalar target,
                        Scalar weight, MlpTape<Scalar>& tape, Vector<Scalar>& parameter_gradient,
                        Matrix<Scalar>* input_gradients) {
  if (net.shape.outputs() != 1) throw InputError("a gradient penalty needs a scalar network");
  const int layers = net.shape.layers();
  const auto batch = inputs.cols();
  const auto at = [](int l) { return static_cast<std::size_t>(l); };
  forward(net, inputs, tape);
  // Input gradient g = W_1^T delta_1 with delta_L = 1, delta_l = sigma'(a_l) e_l,
  // e_l = W_{l+1}^T delta_{l+1}; tape.delta[l] holds delta_{l+1} (0-based).
  tape.delta.resize(at(layers));
  tape.extra.resize(at(2 * layers));  // extra[l]: e_{l+1}, extra[layers + l]: sigma'(a_{l+1})
  tape.delta.back() = Matrix<Scalar>::Ones(1, batch);
  for (int l = layers - 1; l > 0; --l) {
    auto& e = tape.extra[at(l - 1)];
    e.noalias() = net.weight(l).transpose() * tape.delta[at(l)];
    tape.extra[at(layers + l - 1)] =
        derivative<Scalar>(net.shape.activation, tape.pre[at(l - 1)], tape.post[at(l)]);
    tape.delta[at(l - 1)] = e.cwiseProduct(tape.extra[at(layers + l - 1)]);
  }
  const Matrix<Scalar> g = net.weight(0).transpose() * tape.delta[0];
  const Eigen::Array<Scalar, 1, Eigen::Dynamic> norm =
      (g.array().square().colwise().sum() + Scalar(1e-12)).sqrt();
  const auto excess = norm - target;
  const Scalar penalty = excess.square().sum() / static_cast<Scalar>(batch);
  if (input_gradients) *input_gradients = g;
  // u = weight * dP/dg, then reverse through g's computation: first the
  // backward graph (W's appear in it directly), then the forward graph for
  // the pre-activations it read through sigma' (only tanh has sigma'' != 0).
  Matrix<Scalar> nu =
      g.array().rowwise() * (Scalar(2) * weight / static_cast<Scalar>(batch) * excess / norm);
  const auto gw = [&](int l) {
    return Eigen::Map<Matrix<Scalar>>(parameter_gradient.data() + net.shape.weight_offset(l),
                                      net.shape.sizes[l + 1], net.shape.sizes[l]);
  };
  gw(0).noalias() += tape.delta[0] * nu.transpose();
  Matrix<Scalar> adjoint_e;
  std::vector<Matrix<Scalar>> adjoint_a(at(layers));
  nu = net.weight(0) * nu;  // adjoint of delta_1
  for (int l = 1; l < layers; ++l) {
    // delta_l = sigma'(a_l) e_l  (1-based l; 0-based storage l - 1)
    const auto& dsigma = tape.extra[at(layers + l - 1)];
    adjoint_e = nu.cwiseProduct(dsigma);
    if (net.shape.activation == Activation::tanh) {
      const auto& h = tape.post[at(l)];
      adjoint_a[at(l - 1)] =
          (nu.array() * tape.extra[at(l - 1)].array() * Scalar(-2) * h.array() * dsigma.array())
              .matrix();
    }
    gw(l).noalias() += tape.delta[at(l)] * adjoint_e.transpose();
    nu.noalias() = net.weight(l) * adjoint_e;
  }
  if (net.shape.activation == Activation::tanh) {
    Matrix<Scalar> r = Matrix<Scalar>::Zero(net.shape.sizes[layers - 1], batch);
    for (int l = layers - 1; l >= 1; --l) {
      // r: total adjoint of a_l (1-based), which feeds layer l's W and b.
      if (l < layers - 1) {
        const Matrix<Scalar> up = net.weight(l).transpose() * r;
        r = up.cwiseProduct(tape.extra[at(layers + l - 1)]);
      }
      r += adjoint_a[at(l - 1)];
      gw(l - 1).noalias() += r * tape.post[at(l - 1)].transpose();
      Eigen::Map<Vector<Scalar>>(parameter_gradient.data() + net.shape.bias_offset(l - 1),
                                 net.shape.sizes[l]) += r.rowwise().sum();
    }
  }
  return penalty;
}

template struct Mlp<float>;
template struct Mlp<double>;
#define ILGAP_NN_INSTANTIATE(Scalar)                                                          \
  template const Matrix<Scalar>& forward(const Mlp<Scalar>&, const Matrix<Scalar>&,           \
                                         MlpTape<Scalar>&);                                   \
  template void backward(const Mlp<Scalar>&, MlpTape<Scalar>&, const Matrix<Scalar>&,         \
                         Vector<Scalar>&, Matrix<Scalar>*);                                   \
  template Scalar gradient_penalty(const Mlp<Scalar>&, const Matrix<Scalar>&, Scalar, Scalar, \
                                   MlpTape<Scalar>&, Vector<Scalar>&, Matrix<Scalar>*);
ILGAP_NN_INSTANTIATE(float)
ILGAP_NN_INSTANTIATE(double)
#undef ILGAP_NN_INSTANTIATE

}  // namespace ilgap::nn
