#pragma once
// The theory side of the linear-expert setting: the weak-margin parameter μ of
// Assumption A:wm (measured, for the sphere population, and the lemma's
// 2·c_max·√d), and the explicit covering of Corollary linearcov.

#include <vector>

#include <Eigen/Dense>

namespace ilgap {

// Pr(|⟨θ, U⟩| < η) for U uniform on S^{d−1} (any unit θ): U_1² ~ Beta(1/2, (d−1)/2),
// so this is the regularised incomplete beta I_{η²}(1/2, (d−1)/2) (d = 1: 1{η > 1}).
double sphere_margin_cdf(int dimension, double eta);

// The weak-margin lemma's parameter under A:bd: μ = 2·c_max·√d.
double weak_margin_lemma_mu(int dimension, double c_max);

// The smallest μ such that Pr(margin < η) ≤ μ·η for every η in [eta_min, 1/μ]
// (Assumption A:wm with α = 1, the lemma's form), for a discrete margin
// distribution (margins[i] with probability weights[i]; weights need not sum
// to 1: the missing mass counts as margin ∞). eta_min > 0 cuts off the
// atom-dominated scales below which a finite state space has no density
// (the theorem only uses η = 2Lε). Found by bisection to relative 1e-9.
double measured_weak_margin(const std::vector<double>& margins, const std::vector<double>& weights,
                            double eta_min);
// The same for the sphere population (sphere_margin_cdf).
double sphere_weak_margin(int dimension, double eta_min);

// Corollary linearcov's bound on the ξ-covering number of the unit-ball linear
// class in sup norm: (2√d/ξ + 1)^d.
double linear_cover_bound(int dimension, double xi);
// An explicit ξ-net of the unit ball B_2^d: the points of the cubic lattice of
// spacing 2ξ/√d (covering radius ξ) within 1 + ξ of the origin, projected onto
// the ball (projection onto a convex set does not increase distances to its
// points). Since sup_{‖x‖≤1} |⟨x, θ − c⟩| = ‖θ − c‖₂, it is also a ξ-cover of
// the linear class {⟨·, θ⟩} in sup norm. Throws std::invalid_argument beyond
// 10^6 lattice points.
std::vector<Eigen::VectorXd> linear_cover(int dimension, double xi);

}  // namespace ilgap
