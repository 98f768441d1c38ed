#include "firmware/arm/damped_pinv.hpp"

#include <cmath>
#include <limits>

namespace harmoni::arm {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// J·Jᵀ, both triangles.
Matrix6d gram(const Jacobian6x7& J) {
  Matrix6d A;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j <= i; ++j) {
      double a = 0.0;
      for (int k = 0; k < 7; ++k) a += J(i, k) * J(j, k);
      A(i, j) = a;
      A(j, i) = a;
    }
  }
  return A;
}

// Jacobi sweeps in round-robin order: each round rotates three disjoint index pairs, which
// commute, so their three angles are computed from the same matrix and their divisions and
// square roots overlap in the pipeline. 5 rounds cover all 15 pairs. Quadratic convergence:
// over 10,000 Panda Jacobians the largest off-diagonal norm relative to ‖A‖ is 4e-5 after 4
// sweeps and 3e-13 after 5, so the eigenvalues are as accurate as the Gram matrix itself (the
// test checks σ_min against JacobiSVD); a 6th sweep would cost a fifth more for nothing. A fixed
// count keeps the work per frame fixed.
constexpr int kJacobiSweeps = 5;
constexpr int kRoundPairs[5][3][2] = {{{0, 1}, {2, 3}, {4, 5}},
                                      {{0, 2}, {1, 4}, {3, 5}},
                                      {{0, 3}, {1, 5}, {2, 4}},
                                      {{0, 4}, {1, 3}, {2, 5}},
                                      {{0, 5}, {1, 2}, {3, 4}}};

double smallest_eigenvalue(Matrix6d A) {
  for (int sweep = 0; sweep < kJacobiSweeps; ++sweep) {
    for (const auto& round : kRoundPairs) {
      double t[3];
      double c[3];
      double s[3];
      double apq[3];
      for (int m = 0; m < 3; ++m) {
        const int p = round[m][0];
        const int q = round[m][1];
        apq[m] = A(p, q);
        t[m] = 0.0;
        c[m] = 1.0;
        s[m] = 0.0;
        if (apq[m] == 0.0) continue;
        // The rotation that zeroes A(p, q), the smaller of the two angles (Rutishauser).
        const double theta = (A(q, q) - A(p, p)) / (2.0 * apq[m]);
        t[m] = (theta >= 0.0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
        c[m] = 1.0 / std::sqrt(t[m] * t[m] + 1.0);
        s[m] = t[m] * c[m];
      }
      // Gᵀ·A·G on both triangles at once; the (p, q) block becomes diagonal.
      for (int m = 0; m < 3; ++m) {
        const int p = round[m][0];
        const int q = round[m][1];
        for (int k = 0; k < 6; ++k) {
          if (k == p || k == q) continue;
          const double akp = A(k, p);
          const double akq = A(k, q);
          A(k, p) = A(p, k) = c[m] * akp - s[m] * akq;
          A(k, q) = A(q, k) = s[m] * akp + c[m] * akq;
        }
        A(p, p) -= t[m] * apq[m];
        A(q, q) += t[m] * apq[m];
        A(p, q) = A(q, p) = 0.0;
      }
    }
  }
  double m = A(0, 0);
  for (int i = 1; i < 6; ++i) {
    if (!(A(i, i) >= m)) m = A(i, i);  // NaN wins
  }
  return m;
}

// Lower Cholesky factor L of A = J·Jᵀ + λ²I (A = L·Lᵀ), with the reciprocals of its diagonal
// in `inv_diag` so the substitutions multiply instead of divide. Hand-written so the operation
// order is fixed and visible. False if a pivot is not positive or not finite (that also catches
// NaN or inf anywhere in J).
struct Factor {
  Matrix6d L;
  Eigen::Matrix<double, 6, 1> inv_diag;
};

bool cholesky_damped_gram(const Matrix6d& JJt, double lambda, Factor& F) {
  Matrix6d& L = F.L;
  const double lambda2 = lambda * lambda;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j <= i; ++j) {
      double a = JJt(i, j);
      if (i == j) a += lambda2;
      for (int k = 0; k < j; ++k) a -= L(i, k) * L(j, k);
      if (i == j) {
        if (!(a > 0.0) || !std::isfinite(a)) return false;
        L(i, i) = std::sqrt(a);
        F.inv_diag(i) = 1.0 / L(i, i);
      } else {
        L(i, j) = a * F.inv_diag(j);
      }
    }
  }
  return true;
}

// Y = L⁻¹·B for a 6×n right-hand side (forward substitution, in place).
template <int N>
void forward_substitute(const Factor& F, Eigen::Matrix<double, 6, N>& B) {
  const Matrix6d& L = F.L;
  for (int c = 0; c < N; ++c) {
    for (int i = 0; i < 6; ++i) {
      double s = B(i, c);
      for (int k = 0; k < i; ++k) s -= L(i, k) * B(k, c);
      B(i, c) = s * F.inv_diag(i);
    }
  }
}

// X = L⁻ᵀ·Y (back substitution, in place).
template <int N>
void back_substitute(const Factor& F, Eigen::Matrix<double, 6, N>& Y) {
  const Matrix6d& L = F.L;
  for (int c = 0; c < N; ++c) {
    for (int i = 5; i >= 0; --i) {
      double s = Y(i, c);
      for (int k = i + 1; k < 6; ++k) s -= L(k, i) * Y(k, c);
      Y(i, c) = s * F.inv_diag(i);
    }
  }
}

// Both forms share one body, on the Gram matrix and λ.
bool projector_from_gram(const Jacobian6x7& J, const Matrix6d& JJt, double lambda, Matrix7d& N) {
  Factor L;
  if (!cholesky_damped_gram(JJt, lambda, L)) {
    N.setZero();
    return false;
  }
  // Jᵀ·A⁻¹·J = Jᵀ·L⁻ᵀ·L⁻¹·J = Yᵀ·Y with Y = L⁻¹·J: one substitution, and N comes out exactly
  // symmetric.
  Jacobian6x7 Y = J;
  forward_substitute<7>(L, Y);
  for (int i = 0; i < 7; ++i) {
    for (int j = i; j < 7; ++j) {
      double s = 0.0;
      for (int k = 0; k < 6; ++k) s += Y(k, i) * Y(k, j);
      const double n = (i == j ? 1.0 : 0.0) - s;
      N(i, j) = n;
      N(j, i) = n;
    }
  }
  return true;
}

bool project_from_gram(const Jacobian6x7& J, const Matrix6d& JJt, double lambda, const Vector7d& v,
                       Vector7d& out) {
  Factor L;
  if (!cholesky_damped_gram(JJt, lambda, L)) {
    out.setZero();
    return false;
  }
  Eigen::Matrix<double, 6, 1> w;
  for (int i = 0; i < 6; ++i) {
    double s = 0.0;
    for (int k = 0; k < 7; ++k) s += J(i, k) * v(k);
    w(i) = s;
  }
  forward_substitute<1>(L, w);
  back_substitute<1>(L, w);
  for (int k = 0; k < 7; ++k) {
    double s = 0.0;
    for (int i = 0; i < 6; ++i) s += J(i, k) * w(i);
    out(k) = v(k) - s;
  }
  return true;
}

// σ_min from the smallest eigenvalue of J·Jᵀ: rounding can leave a tiny negative one.
double sigma_from_eigenvalue(double ev) {
  if (!std::isfinite(ev)) return std::numeric_limits<double>::quiet_NaN();
  return ev > 0.0 ? std::sqrt(ev) : 0.0;
}

// True if J·Jᵀ − s²·I is positive definite, i.e. every singular value of J exceeds s: a Cholesky
// factorisation that keeps no factor (about 60 ns against 2 µs for the Jacobi sweeps).
bool all_singular_values_above(const Matrix6d& JJt, double s) {
  Matrix6d L;
  const double s2 = s * s;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j <= i; ++j) {
      double a = JJt(i, j);
      if (i == j) a -= s2;
      for (int k = 0; k < j; ++k) a -= L(i, k) * L(j, k);
      if (i == j) {
        if (!(a > 0.0) || !std::isfinite(a)) return false;
        L(i, i) = std::sqrt(a);
      } else {
        L(i, j) = a / L(j, j);
      }
    }
  }
  return true;
}

double lambda_for(const Matrix6d& JJt, const NullspaceDamping& d) {
  // Away from singularities (every σ above the threshold) no damping, without the eigenvalue
  // sweeps; near one, λ from σ_min. Both paths give λ = 0 above the threshold.
  if (all_singular_values_above(JJt, d.sigma_threshold)) return 0.0;
  return singularity_damping(sigma_from_eigenvalue(smallest_eigenvalue(JJt)), d);
}

}  // namespace

NullspaceDamping nullspace_damping_from_params(const core::ParamStore& p) {
  NullspaceDamping d;
  d.sigma_threshold = p.get(core::ParamId::kArmNsSigmaThreshold);
  d.lambda_max = p.get(core::ParamId::kArmNsLambdaMax);
  return d;
}

double smallest_singular_value(const Jacobian6x7& J) {
  return sigma_from_eigenvalue(smallest_eigenvalue(gram(J)));
}

double singularity_damping(double sigma_min, const NullspaceDamping& d) {
  if (!(sigma_min >= 0.0)) return d.lambda_max;  // NaN: as singular as it gets
  if (sigma_min >= d.sigma_threshold) return 0.0;
  const double r = sigma_min / d.sigma_threshold;
  return d.lambda_max * std::sqrt(1.0 - r * r);
}

bool damped_pinv_of_transpose(const Jacobian6x7& J, double lambda, Jacobian6x7& out) {
  Factor L;
  if (!cholesky_damped_gram(gram(J), lambda, L)) {
    out.setZero();
    return false;
  }
  out = J;
  forward_substitute<7>(L, out);
  back_substitute<7>(L, out);
  return true;
}

bool nullspace_projector(const Jacobian6x7& J, double lambda, Matrix7d& N) {
  return projector_from_gram(J, gram(J), lambda, N);
}

bool nullspace_projector(const Jacobian6x7& J, const NullspaceDamping& d, Matrix7d& N) {
  const Matrix6d JJt = gram(J);
  return projector_from_gram(J, JJt, lambda_for(JJt, d), N);
}

bool project_nullspace(const Jacobian6x7& J, double lambda, const Vector7d& v, Vector7d& out) {
  return project_from_gram(J, gram(J), lambda, v, out);
}

bool project_nullspace(const Jacobian6x7& J, const NullspaceDamping& d, const Vector7d& v,
                       Vector7d& out) {
  const Matrix6d JJt = gram(J);
  return project_from_gram(J, JJt, lambda_for(JJt, d), v, out);
}

}  // namespace harmoni::arm
