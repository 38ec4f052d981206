/// @file
/// Numeric inverse kinematics for any `ForwardKinematics` model: damped least squares with
/// adaptive damping, joint limits as hard bounds, and joint-limit avoidance in the Jacobian's
/// null space. The fallback for arms without a closed form, and a second opinion in tests.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>

#include "kpo/core/error.hpp"
#include "kpo/core/random.hpp"
#include "kpo/robot/concepts.hpp"
#include "kpo/robot/ik_result.hpp"

namespace kpo {

/// Options of `solve_dls`.
struct dls_options {
  int max_iterations = 300;       ///< per attempt
  double tolerance = 1e-10;       ///< on the position error [m] and the rotation error [rad]
  double damping = 1e-2;          ///< initial damping λ (adapted: halved on progress, ×4 if not)
  double min_damping = 1e-10;     ///< lower bound of λ
  double max_damping = 1e2;       ///< an attempt stops when λ must exceed this
  double null_space_gain = 0.05;  ///< joint-limit avoidance step, in units of the range
  double max_step = 0.4;          ///< largest joint change per iteration [rad]
  int restarts = 10;              ///< further attempts from random in-limit configurations
  std::uint64_t random_seed = 0;  ///< seed of those configurations (a `kpo::random_seed`)
};

namespace detail {

/// Pose error (target − current) as (position, rotation vector), both in the reference frame.
template <class = void>
inline Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d& target,
                                              const Eigen::Isometry3d& current) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - current.translation();
  const Eigen::AngleAxisd aa(target.linear() * current.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

template <class K, class V, class J>
Eigen::Isometry3d forward_with_jacobian(const K& k, const V& q, J& jac) {
  if constexpr (requires { k.forward(q, jac); }) {
    return k.forward(q, jac);
  } else {
    jac = k.jacobian(q);
    return k.forward(q);
  }
}

}  // namespace detail

/// Solves `forward(q) = target` by damped least squares (Levenberg–Marquardt damping on
/// `Δq = Jᵀ(JJᵀ + λ²I)⁻¹e`), keeping q inside the joint limits (joints pinned at a limit drop
/// out of the step) and adding `(I − J⁺J)·(−k∇H)` with H the squared normalised distance to
/// the middle of the ranges (Liégeois' joint-limit avoidance). Starts at `seed` (clamped to
/// the limits), then `opt.restarts` random in-limit configurations.
///
/// Returns `success` with in-limit joints when both errors are below `opt.tolerance`,
/// otherwise `not_converged` with the best joints found. Cost: O(iterations · dof²).
/// @throws invalid_kinematics for a malformed seed or a non-finite target.
template <ForwardKinematics K>
[[nodiscard]] ik_result<typename K::joint_vector> solve_dls(const K& k,
                                                            const Eigen::Isometry3d& target,
                                                            const typename K::joint_vector& seed,
                                                            const dls_options& opt = {}) {
  using vec = typename K::joint_vector;
  if (!target.matrix().allFinite()) detail::raise<invalid_kinematics>("target pose is not finite");
  const int n = k.dof();
  if (seed.size() != n)
    detail::raise<invalid_kinematics>("expected " + std::to_string(n) + " joint values, got " +
                                      std::to_string(seed.size()));
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(seed(i)))
      detail::raise<invalid_kinematics>("joint " + std::to_string(i + 1) + " is not finite");
  const vec lo = k.lower_limits(), hi = k.upper_limits();
  vec mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(half(i)) || half(i) <= 0) {  // unbounded joint: no avoidance
      mid(i) = 0;
      half(i) = std::numeric_limits<double>::infinity();
    }

  ik_result<vec> best;
  best.q = seed;
  double best_err = std::numeric_limits<double>::infinity();
  random_engine rng(opt.random_seed);
  using jac_t = Eigen::Matrix<double, 6, vec::RowsAtCompileTime>;
  jac_t jac;
  int total = 0;

  for (int attempt = 0; attempt <= opt.restarts; ++attempt) {
    vec q = seed;
    if (attempt > 0)
      for (int i = 0; i < n; ++i) {
        const double a = std::isfinite(lo(i)) ? lo(i) : -std::numbers::pi;
        const double b = std::isfinite(hi(i)) ? hi(i) : std::numbers::pi;
        q(i) = rng.uniform(a, b);
      }
    q = q.cwiseMax(lo).cwiseMin(hi);
    Eigen::Isometry3d t = detail::forward_with_jacobian(k, q, jac);
    Eigen::Matrix<double, 6, 1> e = detail::pose_error(target, t);
    double err = e.squaredNorm();
    double lambda = opt.damping;
    for (int it = 0; it < opt.max_iterations; ++it, ++total) {
      if (e.template head<3>().norm() < opt.tolerance &&
          e.template tail<3>().norm() < opt.tolerance) {
        best.status = ik_status::success;
        best.q = q;
        best.iterations = total;
        return best;
      }
      // Step with the joints that sit at a limit and would be pushed outwards removed.
      jac_t ja = jac;
      vec dq;
      for (int pass = 0; pass < 2; ++pass) {
        const Eigen::Matrix<double, 6, 6> a =
            ja * ja.transpose() + lambda * lambda * Eigen::Matrix<double, 6, 6>::Identity();
        const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(a);
        // The null-space motion is first-order invisible to the task but not second-order:
        // it is switched off close to the solution so the final steps are pure Gauss–Newton.
        const double gain = err > 1e-6 ? opt.null_space_gain : 0.0;
        vec z = (mid - q).cwiseQuotient(half.cwiseProduct(half)) * gain;
        for (int i = 0; i < n; ++i)
          if (!std::isfinite(half(i))) z(i) = 0;
        dq = ja.transpose() * ldlt.solve(e) + z - ja.transpose() * ldlt.solve(ja * z);
        bool pinned = false;
        for (int i = 0; i < n; ++i)
          if ((q(i) <= lo(i) && dq(i) < 0) || (q(i) >= hi(i) && dq(i) > 0)) {
            if (ja.col(i).squaredNorm() > 0) pinned = true;
            ja.col(i).setZero();
          }
        if (!pinned) break;
      }
      const double big = dq.cwiseAbs().maxCoeff();
      if (big > opt.max_step) dq *= opt.max_step / big;
      const vec qn = (q + dq).cwiseMax(lo).cwiseMin(hi);
      jac_t jn;
      const Eigen::Isometry3d tn = detail::forward_with_jacobian(k, qn, jn);
      const Eigen::Matrix<double, 6, 1> en = detail::pose_error(target, tn);
      const double errn = en.squaredNorm();
      if (errn < err) {
        q = qn;
        jac = jn;
        e = en;
        err = errn;
        lambda = std::max(lambda * 0.5, opt.min_damping);
      } else {
        lambda *= 4.0;
        if (lambda > opt.max_damping) break;
      }
    }
    if (err < best_err) {
      best_err = err;
      best.q = q;
    }
    if (e.template head<3>().norm() < opt.tolerance &&
        e.template tail<3>().norm() < opt.tolerance) {
      best.status = ik_status::success;
      best.q = q;
      best.iterations = total;
      return best;
    }
  }
  best.status = ik_status::not_converged;
  best.iterations = total;
  return best;
}

/// Any `ForwardKinematics` model made a `Kinematics` model by `solve_dls`: another arm without
/// a closed form plugs into the manipulation layer this way (`dls_kinematics<serial_chain<6>>`).
template <ForwardKinematics K>
class dls_kinematics {
 public:
  using joint_vector = typename K::joint_vector;

  explicit dls_kinematics(K model, dls_options opt = {}) : model_(std::move(model)), opt_(opt) {}

  [[nodiscard]] const K& model() const noexcept { return model_; }
  [[nodiscard]] const dls_options& options() const noexcept { return opt_; }
  [[nodiscard]] int dof() const { return model_.dof(); }
  template <class V>
  [[nodiscard]] Eigen::Isometry3d forward(const V& q) const {
    return model_.forward(q);
  }
  template <class V>
  [[nodiscard]] auto jacobian(const V& q) const {
    return model_.jacobian(q);
  }
  [[nodiscard]] joint_vector lower_limits() const { return model_.lower_limits(); }
  [[nodiscard]] joint_vector upper_limits() const { return model_.upper_limits(); }
  [[nodiscard]] joint_vector max_speeds() const { return model_.max_speeds(); }
  /// `solve_dls(model(), pose, seed, options())`.
  [[nodiscard]] ik_result<joint_vector> inverse(const Eigen::Isometry3d& pose,
                                                const joint_vector& seed) const {
    return solve_dls(model_, pose, seed, opt_);
  }

 private:
  K model_;
  dls_options opt_;
};

}  // namespace kpo
