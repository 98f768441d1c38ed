#pragma once
// The pseudo-inverse and the null-space projector of eq. 3:
//   tau_ns = (I - Jᵀ·(Jᵀ)⁺)·(alpha·(q_ns - q) - beta·dq)
// with (Jᵀ)⁺ = (J·Jᵀ + λ²·I)⁻¹·J (panda.md §4: equal to the damped SVD form σ/(σ² + λ²) used by
// franka_ros). One fixed 6×6 Cholesky factorisation replaces the 7×6 SVD.
//
// DESIGN §1 wants the exact pseudo-inverse away from singularities, damped only near them, so N is
// an exact projector in normal use. The NullspaceDamping overloads pick λ from the smallest
// singular value σ_min of J (Maciejewski and Klein's variable damping):
//   λ² = λ_max²·(1 − (σ_min/ε)²) for σ_min < ε, else 0.
// J·Jᵀ + λ²I then never has an eigenvalue below min(ε², λ_max²), so the factorisation stays well
// conditioned at and through a singularity, and N's eigenvalues λ²/(σ² + λ²) stay in [0, 1].
// With λ_max = ε the eigenvalue of the weakest direction is exactly 1 − (σ_min/ε)²: it fades in
// evenly. A λ_max well above ε crowds the whole fade into the last few percent below ε, where
// N then changes abruptly with q (λ_max = 4ε: 0.12 per 0.5 mrad step at the stretched elbow,
// against 0.009 with λ_max = ε), so the defaults are ε = λ_max = 0.05.
// The constant-λ overloads are kept for comparison (tests, benchmark).
// Fixed-size, no heap, no exceptions, fixed work (no iteration to a tolerance).
#include <Eigen/Core>

#include "firmware/core/params.hpp"

namespace harmoni::arm {

using Jacobian6x7 = Eigen::Matrix<double, 6, 7>;
using Matrix7d = Eigen::Matrix<double, 7, 7>;
using Vector7d = Eigen::Matrix<double, 7, 1>;

struct NullspaceDamping {
  double sigma_threshold = core::kParamDefault<core::ParamId::kArmNsSigmaThreshold>;  // ε
  double lambda_max = core::kParamDefault<core::ParamId::kArmNsLambdaMax>;            // λ_max
};

// The arm.ns.* section of param_list.inc.
NullspaceDamping nullspace_damping_from_params(const core::ParamStore& p);

// σ_min of J: the square root of the smallest eigenvalue of J·Jᵀ, by a fixed number of cyclic
// Jacobi sweeps over the 6×6 symmetric matrix. NaN if J holds NaN or inf.
double smallest_singular_value(const Jacobian6x7& J);

// λ for a given σ_min (the formula above). A NaN σ_min counts as singular (λ = λ_max).
double singularity_damping(double sigma_min, const NullspaceDamping& d);

// (Jᵀ)⁺ = (J·Jᵀ + λ²I)⁻¹·J, 6×7. Its transpose is the damped J⁺ = Jᵀ·(J·Jᵀ + λ²I)⁻¹.
// Returns false (and zeroes `out`) when J·Jᵀ + λ²I is not positive definite: J holds NaN or inf,
// or λ = 0 at a singular J.
bool damped_pinv_of_transpose(const Jacobian6x7& J, double lambda, Jacobian6x7& out);

// N = I₇ − Jᵀ·(Jᵀ)⁺ = I₇ − Jᵀ·(J·Jᵀ + λ²I)⁻¹·J, symmetric. For λ = 0 and full-rank J it is the
// orthogonal projector onto the null space of J; for λ > 0 it is not an exact projector. Returns
// false (and zeroes `N`, so no null-space torque passes) under the same conditions as above.
bool nullspace_projector(const Jacobian6x7& J, double lambda, Matrix7d& N);
bool nullspace_projector(const Jacobian6x7& J, const NullspaceDamping& d, Matrix7d& N);

// N·v without forming N (v − Jᵀ·(J·Jᵀ + λ²I)⁻¹·(J·v)): eq. 3 with v = alpha·(q_ns − q) − beta·dq.
// Returns false (and zeroes `out`) under the same conditions as above.
bool project_nullspace(const Jacobian6x7& J, double lambda, const Vector7d& v, Vector7d& out);
bool project_nullspace(const Jacobian6x7& J, const NullspaceDamping& d, const Vector7d& v,
                       Vector7d& out);

}  // namespace harmoni::arm
