#pragma once
// The MuJoCo walkers' experimental setup, shared by the `ilgap walker`
// subcommands: the variants, Table datasplit's |D1| and BC's class.
#include <string>

#include "ilgap/walkers/bc.hpp"
#include "ilgap/walkers/env.hpp"

namespace ilgap::cli {

// The standard task, the paper's i.i.d. action noise, and the initial-velocity
// shift (learner only; demonstrations start from the standard reset).
struct Variant {
  std::string name = "standard";
  double shift_sigma = 0.1;
  walkers::EnvOptions expert_env(walkers::Task task) const;
  walkers::EnvOptions learner_env(walkers::Task task) const;
};

// InputError unless standard, noisy or shifted.
void check_variant(const std::string& name);

// Table datasplit: |D1| = 4, 10, 16 for N = 6, 12, 18 (noisy Walker2d: 5, 10, 14).
int default_d1(int n, walkers::Task task, const std::string& variant);

// features: linear or fourier (InputError otherwise).
walkers::BcConfig bc_config(const std::string& features, int n_fourier, double ridge);

}  // namespace ilgap::cli
