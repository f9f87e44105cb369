// Throughput of the dense networks (nn/) on SAC-sized work, against a plain
// Eigen GEMM of the same precision (the FLOP rate the kernels could reach):
//   ilgap_nn_bench update --width 256 --batch 256 --obs 17 --act 6 [--double]
// One "update" is the network work of one SAC gradient step with twin
// critics: the target actor and both target critics forward on s', both
// critics forward and backward on (s, a), the actor forward, both critics
// forward and backward to the action, the actor backward, three Adam steps
// and two soft target updates. Prints one JSON object.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <random>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "ilgap/nn/adam.hpp"
#include "ilgap/nn/mlp.hpp"

namespace {

using namespace ilgap::nn;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

template <class Scalar>
Matrix<Scalar> filled(Eigen::Index rows, Eigen::Index cols, double value) {
  return Matrix<Scalar>::Constant(rows, cols, static_cast<Scalar>(value));
}

// Rate of C = A B for n x n matrices, repeated for `seconds`.
template <class Scalar>
double gemm_flops_per_second(int n, double seconds) {
  Matrix<Scalar> a = Matrix<Scalar>::Random(n, n), b = Matrix<Scalar>::Random(n, n), c(n, n);
  long reps = 0;
  const auto start = Clock::now();
  do {
    c.noalias() = a * b;
    a(0, 0) += c(0, 0) * Scalar(1e-30);  // keep the product live
    ++reps;
  } while (seconds_since(start) < seconds);
  return 2.0 * n * n * n * static_cast<double>(reps) / seconds_since(start);
}

template <class Scalar>
nlohmann::json update_bench(int width, int depth, int batch, int obs, int act, double seconds) {
  const MlpShape actor_shape = mlp_shape(obs, width, depth, 2 * act);
  const MlpShape critic_shape = mlp_shape(obs + act, width, depth, 1);
  Mlp<Scalar> actor = Mlp<Scalar>::orthogonal(actor_shape, 1);
  Mlp<Scalar> q1 = Mlp<Scalar>::orthogonal(critic_shape, 2),
              q2 = Mlp<Scalar>::orthogonal(critic_shape, 3);
  Mlp<Scalar> t1 = q1, t2 = q2;
  Adam<Scalar> actor_opt(actor_shape.parameter_count(), {}),
      q1_opt(critic_shape.parameter_count(), {}), q2_opt(critic_shape.parameter_count(), {});
  MlpTape<Scalar> ta, tq1, tq2, tt1, tt2;
  const Matrix<Scalar> s = filled<Scalar>(obs, batch, 0.1),
                       s_next = filled<Scalar>(obs, batch, 0.2);
  Matrix<Scalar> sa(obs + act, batch), dq(1, batch), dsa;
  Vector<Scalar> ga(actor_shape.parameter_count()), g1(critic_shape.parameter_count()),
      g2(critic_shape.parameter_count()), scratch(critic_shape.parameter_count());
  const auto one_update = [&] {
    // Critic targets.
    const auto& next = forward(actor, s_next, ta);
    sa.topRows(obs) = s_next;
    sa.bottomRows(act) = next.topRows(act).array().tanh().matrix();
    forward(t1, sa, tt1);
    forward(t2, sa, tt2);
    const Matrix<Scalar> y = tt1.output().cwiseMin(tt2.output());
    // Critic regression.
    sa.topRows(obs) = s;
    g1.setZero();
    g2.setZero();
    dq = forward(q1, sa, tq1) - y;
    backward(q1, tq1, dq, g1);
    dq = forward(q2, sa, tq2) - y;
    backward(q2, tq2, dq, g2);
    q1_opt.step(q1.parameters, g1);
    q2_opt.step(q2.parameters, g2);
    // Actor through the critics' action gradient.
    const auto& out = forward(actor, s, ta);
    sa.bottomRows(act) = out.topRows(act).array().tanh().matrix();
    forward(q1, sa, tq1);
    forward(q2, sa, tq2);
    dq.setConstant(Scalar(-1) / static_cast<Scalar>(batch));
    scratch.setZero();
    backward(q1, tq1, dq, scratch, &dsa);
    Matrix<Scalar> dout = Matrix<Scalar>::Zero(2 * act, batch);
    dout.topRows(act) = dsa.bottomRows(act);
    backward(q2, tq2, dq, scratch, &dsa);
    dout.topRows(act) += dsa.bottomRows(act);
    ga.setZero();
    backward(actor, ta, dout, ga);
    actor_opt.step(actor.parameters, ga);
    soft_update(t1.parameters, q1.parameters, 0.02);
    soft_update(t2.parameters, q2.parameters, 0.02);
  };
  one_update();  // allocate the tapes
  long updates = 0;
  const auto start = Clock::now();
  do {
    one_update();
    ++updates;
  } while (seconds_since(start) < seconds);
  const double elapsed = seconds_since(start);
  // FLOPs: forward = 1, backward with input gradient = 2 forwards' worth.
  const double actor_f = forward_flops_per_sample(actor_shape) * batch,
               critic_f = forward_flops_per_sample(critic_shape) * batch;
  const double flops = actor_f * (1 + 1 + 2) + critic_f * (2 + 2 * 3 + 2 * 3);
  const double rate = static_cast<double>(updates) / elapsed;
  const double gemm = gemm_flops_per_second<Scalar>(256, seconds);
  return {{"width", width},
          {"depth", depth},
          {"batch", batch},
          {"obs", obs},
          {"act", act},
          {"precision", sizeof(Scalar) == 4 ? "float32" : "float64"},
          {"updates_per_second", rate},
          {"flops_per_update", flops},
          {"update_gflops", rate * flops * 1e-9},
          {"gemm256_gflops", gemm * 1e-9},
          {"fraction_of_gemm", rate * flops / gemm}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Dense-network throughput against a plain GEMM"};
  int width = 256, depth = 2, batch = 256, obs = 17, act = 6;
  double seconds = 3;
  bool use_double = false;
  auto* update = app.add_subcommand("update", "one SAC-sized update (twin critics)");
  update->add_option("--width", width);
  update->add_option("--depth", depth);
  update->add_option("--batch", batch);
  update->add_option("--obs", obs);
  update->add_option("--act", act);
  update->add_option("--seconds", seconds);
  update->add_flag("--double", use_double);
  app.require_subcommand(1);
  CLI11_PARSE(app, argc, argv);
  const auto result = use_double ? update_bench<double>(width, depth, batch, obs, act, seconds)
                                 : update_bench<float>(width, depth, batch, obs, act, seconds);
  std::cout << result.dump() << "\n";
}
