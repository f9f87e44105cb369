// Dense networks (nn/): gradients against finite differences, the gradient
// penalty's double backpropagation, Adam and OAdam on a quadratic and on the
// bilinear game min_x max_y x y, orthogonal initialisation and weight files.

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "ilgap/errors.hpp"
#include "ilgap/nn/adam.hpp"
#include "ilgap/nn/mlp.hpp"
#include "ilgap/nn/mlp_io.hpp"

namespace {

using namespace ilgap::nn;
using ilgap::InputError;

Eigen::MatrixXd random_matrix(Eigen::Index rows, Eigen::Index cols, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = gauss(rng);
  return m;
}

// A network with random (not orthogonal) biases too, so every parameter matters.
Mlp<double> random_net(MlpShape shape, std::uint64_t seed) {
  Mlp<double> net = Mlp<double>::orthogonal(shape, seed, 1.2, 0.8);
  for (int l = 0; l < shape.layers(); ++l)
    net.bias(l) = 0.3 * random_matrix(shape.sizes[l + 1], 1, seed + 100 + l);
  return net;
}

// Loss L = sum(c .* y): dL/dy = c.
double weighted_output(const Mlp<double>& net, const Eigen::MatrixXd& x, const Eigen::MatrixXd& c) {
  return net(x).cwiseProduct(c).sum();
}

TEST_CASE("MLP backward matches finite differences in every layer", "[nn]") {
  for (const Activation act : {Activation::relu, Activation::tanh}) {
    const MlpShape shape{{4, 6, 5, 3}, act};
    const Mlp<double> net = random_net(shape, 7);
    const Eigen::MatrixXd x = random_matrix(4, 5, 1), c = random_matrix(3, 5, 2);
    MlpTape<double> tape;
    forward(net, x, tape);
    Eigen::VectorXd grad = Eigen::VectorXd::Zero(shape.parameter_count());
    Eigen::MatrixXd dx;
    backward(net, tape, c, grad, &dx);
    const double h = 1e-6;
    double worst = 0;
    for (Eigen::Index i = 0; i < grad.size(); ++i) {
      Mlp<double> plus = net, minus = net;
      plus.parameters[i] += h;
      minus.parameters[i] -= h;
      const double fd = (weighted_output(plus, x, c) - weighted_output(minus, x, c)) / (2 * h);
      worst = std::max(worst, std::abs(fd - grad[i]));
    }
    CHECK(worst < 1e-6);
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      Eigen::MatrixXd xp = x, xm = x;
      xp.data()[i] += h;
      xm.data()[i] -= h;
      const double fd = (weighted_output(net, xp, c) - weighted_output(net, xm, c)) / (2 * h);
      CHECK(dx.data()[i] == Approx(fd).margin(1e-6));
    }
    // backward adds: a second call doubles the gradient.
    Eigen::VectorXd twice = grad;
    backward(net, tape, c, twice);
    CHECK((twice - 2 * grad).norm() < 1e-12 * (1 + grad.norm()));
  }
}

TEST_CASE("gradient penalty: input gradients and their parameter gradient match finite differences",
          "[nn]") {
  for (const Activation act : {Activation::relu, Activation::tanh}) {
    const MlpShape shape{{3, 7, 6, 1}, act};
    const Mlp<double> net = random_net(shape, 11);
    const Eigen::MatrixXd x = random_matrix(3, 6, 3);
    const double target = 0.4, weight = 10;
    MlpTape<double> tape;
    Eigen::VectorXd grad = Eigen::VectorXd::Zero(shape.parameter_count());
    Eigen::MatrixXd g;
    const double p = gradient_penalty(net, x, target, weight, tape, grad, &g);
    const double h = 1e-6;
    // g_j = grad_x f(x_j).
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      Eigen::MatrixXd xp = x, xm = x;
      xp.data()[i] += h;
      xm.data()[i] -= h;
      const double fd = (net(xp).sum() - net(xm).sum()) / (2 * h);
      CHECK(g.data()[i] == Approx(fd).margin(1e-7));
    }
    // P itself, from the finite-difference input gradients' norms.
    double direct = 0;
    for (Eigen::Index j = 0; j < x.cols(); ++j)
      direct += std::pow(std::sqrt(g.col(j).squaredNorm() + 1e-12) - target, 2) /
                static_cast<double>(x.cols());
    CHECK(p == Approx(direct).epsilon(1e-12));
    CHECK(p > 0);
    // weight * dP/dtheta against finite differences of P (second derivatives).
    const auto penalty = [&](const Mlp<double>& n) {
      MlpTape<double> t;
      Eigen::VectorXd unused = Eigen::VectorXd::Zero(shape.parameter_count());
      return gradient_penalty(n, x, target, weight, t, unused);
    };
    double worst = 0, largest = 0;
    for (Eigen::Index i = 0; i < grad.size(); ++i) {
      Mlp<double> plus = net, minus = net;
      plus.parameters[i] += h;
      minus.parameters[i] -= h;
      const double fd = weight * (penalty(plus) - penalty(minus)) / (2 * h);
      worst = std::max(worst, std::abs(fd - grad[i]));
      largest = std::max(largest, std::abs(grad[i]));
    }
    CHECK(largest > 1e-3);  // the check below is not vacuous
    CHECK(worst < 1e-6 * weight);
  }
}

TEST_CASE("float32 and float64 networks agree, and passes are deterministic", "[nn]") {
  const MlpShape shape = mlp_shape(17, 64, 2, 6);
  const Mlp<double> net = Mlp<double>::orthogonal(shape, 5);
  const Mlp<float> single{shape, net.parameters.cast<float>()};
  const Eigen::MatrixXd x = random_matrix(17, 32, 4);
  const Eigen::MatrixXd y = net(x);
  const Eigen::MatrixXf ys = single(x.cast<float>());
  CHECK((ys.cast<double>() - y).cwiseAbs().maxCoeff() < 1e-4 * (1 + y.cwiseAbs().maxCoeff()));
  CHECK(single(x.cast<float>()) == ys);
  CHECK(Mlp<float>::orthogonal(shape, 5).parameters == Mlp<float>::orthogonal(shape, 5).parameters);
  CHECK(Mlp<float>::orthogonal(shape, 5).parameters != Mlp<float>::orthogonal(shape, 6).parameters);
}

TEST_CASE("orthogonal initialisation: orthonormal rows or columns times the gain, zero biases",
          "[nn]") {
  const MlpShape shape{{5, 8, 3}, Activation::relu};
  const Mlp<double> net = Mlp<double>::orthogonal(shape, 2, std::sqrt(2.0), 0.01);
  const Eigen::MatrixXd w0 = net.weight(0);  // 8 x 5, tall: W^T W = 2 I
  CHECK((w0.transpose() * w0 - 2 * Eigen::MatrixXd::Identity(5, 5)).norm() < 1e-12);
  const Eigen::MatrixXd w1 = net.weight(1);  // 3 x 8, wide: W W^T = 1e-4 I
  CHECK((w1 * w1.transpose() - 1e-4 * Eigen::MatrixXd::Identity(3, 3)).norm() < 1e-15);
  CHECK(net.bias(0).isZero());
  CHECK(net.bias(1).isZero());
  CHECK(shape.parameter_count() == 8 * 5 + 8 + 3 * 8 + 3);
}

TEST_CASE("Adam and OAdam minimise an ill-conditioned quadratic", "[nn]") {
  for (const bool optimistic : {false, true}) {
    Eigen::VectorXd a(3), centre(3), theta = Eigen::VectorXd::Zero(3);
    a << 100.0, 1.0, 0.01;
    centre << 1.0, -2.0, 0.5;
    Adam<double> adam(3, {.learning_rate = 0.01, .optimistic = optimistic});
    for (int t = 0; t < 20000; ++t) adam.step(theta, a.cwiseProduct(theta - centre));
    CHECK((theta - centre).cwiseAbs().maxCoeff() < 1e-3);
  }
}

// min_x max_y x y: simultaneous play, each player with its own optimiser; the
// unique equilibrium is (0, 0). Without momentum (beta1 = 0): with beta1 = 0.9
// neither variant converges on this game.
double bilinear_distance(bool optimistic, int steps) {
  Eigen::VectorXd x(1), y(1);
  x << 1.0;
  y << 1.0;
  Adam<double> px(1, {.learning_rate = 0.03, .beta1 = 0.0, .optimistic = optimistic});
  Adam<double> py(1, {.learning_rate = 0.03, .beta1 = 0.0, .optimistic = optimistic});
  for (int t = 0; t < steps; ++t) {
    const Eigen::VectorXd gx = y, gy = -x;  // y ascends x y: descends -x y
    px.step(x, gx);
    py.step(y, gy);
  }
  return std::hypot(x[0], y[0]);
}

TEST_CASE("on min_x max_y x y optimistic Adam converges, plain Adam does not", "[nn]") {
  const double start = std::sqrt(2.0);
  CHECK(bilinear_distance(true, 5000) < 0.01 * start);
  // Plain Adam spirals outwards, further the longer it plays.
  CHECK(bilinear_distance(false, 2000) > 1.2 * start);
  CHECK(bilinear_distance(false, 5000) > bilinear_distance(false, 2000));
}

TEST_CASE("weight files round-trip bit for bit", "[nn]") {
  const MlpShape shape{{4, 9, 2}, Activation::tanh};
  const Mlp<double> net = random_net(shape, 3);
  const nlohmann::json meta = {{"what", "test"}};
  const Mlp<double> back =
      mlp_from_json<double>(nlohmann::json::parse(to_json(net, meta).dump()), "t");
  CHECK(back.parameters == net.parameters);
  CHECK(back.shape.sizes == shape.sizes);
  CHECK(back.shape.activation == Activation::tanh);
  const Mlp<float> single{shape, net.parameters.cast<float>()};
  const auto dir = std::filesystem::temp_directory_path() /
                   ("ilgap-nn-" + std::to_string(std::random_device{}()));
  std::filesystem::create_directories(dir);
  write_mlp(single, dir / "net.json", meta);
  CHECK(read_mlp<float>(dir / "net.json").parameters == single.parameters);
  std::filesystem::remove_all(dir);
}

TEST_CASE("bad weight files are input errors naming the field", "[nn]") {
  const nlohmann::json good = to_json(random_net({{2, 3, 1}, Activation::relu}, 1));
  const auto message = [](const nlohmann::json& j) -> std::string {
    try {
      mlp_from_json<double>(j, "net.json");
    } catch (const InputError& e) {
      return e.what();
    }
    return "accepted";
  };
  CHECK_NOTHROW(mlp_from_json<double>(good, "net.json"));
  nlohmann::json j = good;
  j["layers"][1]["weights"][0].push_back(1.0);
  CHECK_THAT(message(j), Catch::Contains("net.json") && Catch::Contains("layers[1].weights[0]"));
  j = good;
  j["layers"][0]["bias"][2] = "x";
  CHECK_THAT(message(j), Catch::Contains("layers[0].bias[2]"));
  j = good;
  j["activation"] = "sigmoid";
  CHECK_THAT(message(j), Catch::Contains("activation") && Catch::Contains("sigmoid"));
  j = good;
  j["format"] = "ilgap-linear-policy-1";
  CHECK_THAT(message(j), Catch::Contains("format"));
  j = good;
  j["sizes"][1] = 4;
  CHECK_THAT(message(j), Catch::Contains("layers[0].weights"));
  j = good;
  j["layers"][0].erase("bias");
  CHECK_THAT(message(j), Catch::Contains("bias"));
  j = good;
  j["layers"][0]["weights"][0][0] = 1e300;
  CHECK_THAT(
      [&] {
        try {
          mlp_from_json<float>(j, "net.json");
        } catch (const InputError& e) {
          return std::string(e.what());
        }
        return std::string("accepted");
      }(),
      Catch::Contains("layers[0].weights[0][0]") && Catch::Contains("float32"));
  j = good;
  j["extra"] = 1;
  CHECK_THAT(message(j), Catch::Contains("extra"));
}

}  // namespace
