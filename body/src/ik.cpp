// ik.cpp - damped least-squares IK with a task hierarchy (pins, targets + CoM, posture).
#include "kme/body/ik.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "kme/body/balance.hpp"

namespace kme::body {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using RowJac = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>;

constexpr double kOrientationWeight = 0.2;   // m per rad for orientation targets (level 2)
constexpr double kMaxRootTranslation = 0.05; // m per iteration
constexpr int kStallIterations = 12;
constexpr double kErrorDamping = 0.2;      // damping per metre of remaining error

// one variable of the solve: a free root dof, or a description joint (with its motor's follower)
struct Var {
  int joint = -1;                             // description joint, -1 for a root dof
  std::vector<std::pair<int, double>> dofs;   // model dofs it moves and d(model)/d(variable)
};

// axis * angle of the rotation from `current` to `goal` (world)
Eigen::Vector3d rotation_error(const Quat& goal, const Quat& current) {
  mjtNum conj[4] = {current[0], -current[1], -current[2], -current[3]};
  mjtNum g[4] = {goal[0], goal[1], goal[2], goal[3]};
  mjtNum q[4];
  mju_mulQuat(q, g, conj);
  if (q[0] < 0)
    for (double& x : q) x = -x;  // the short way round
  mjtNum v[3];
  mju_quat2Vel(v, q, 1.0);
  return {v[0], v[1], v[2]};
}

Quat multiply(const Quat& a, const Quat& b) {
  mjtNum qa[4] = {a[0], a[1], a[2], a[3]}, qb[4] = {b[0], b[1], b[2], b[3]}, r[4];
  mju_mulQuat(r, qa, qb);
  return {r[0], r[1], r[2], r[3]};
}

// J^T (J J^T + lambda^2 I)^-1
MatrixXd damped_pinv(const MatrixXd& j, double lambda) {
  MatrixXd a = j * j.transpose();
  a.diagonal().array() += lambda * lambda;
  return j.transpose() * a.ldlt().solve(MatrixXd::Identity(a.rows(), a.cols()));
}

// I - J^+ J with an exact pseudo-inverse: what lower priorities may still change (a damped one
// would let them leak into the task)
MatrixXd null_space(const MatrixXd& j) {
  const Eigen::CompleteOrthogonalDecomposition<MatrixXd> cod(j);
  return MatrixXd::Identity(j.cols(), j.cols()) - cod.pseudoInverse() * j;
}

// a point inside the polygon with at least `margin` to its edge, on the way from p to the centroid
Point2 pushed_inside(const std::vector<Point2>& hull, Point2 p, double margin) {
  const Point2 c = centroid(hull);
  const double at_centre = signed_distance(hull, c);
  if (at_centre <= margin) return c;
  double lo = 0, hi = 1;  // fraction of the way to the centre
  for (int k = 0; k < 30; ++k) {
    const double mid = 0.5 * (lo + hi);
    const Point2 q{p.x + mid * (c.x - p.x), p.y + mid * (c.y - p.y)};
    (signed_distance(hull, q) >= margin ? hi : lo) = mid;
  }
  return {p.x + hi * (c.x - p.x), p.y + hi * (c.y - p.y)};
}

}  // namespace

std::optional<IkTarget> make_target(const BodyModel& model, std::string_view name, const Vec3& position,
                                    std::string* error) {
  const mjModel* m = model.model();
  IkTarget t;
  t.position = position;
  if (const int body = model.body_id(name); body > 0) {
    t.body = body;
    return t;
  }
  if (const int site = model.site_id(name); site >= 0) {
    t.body = m->site_bodyid[site];
    t.point = {m->site_pos[3 * site], m->site_pos[3 * site + 1], m->site_pos[3 * site + 2]};
    return t;
  }
  if (error) {
    std::string bodies;
    for (int b = 1; b < m->nbody; ++b) bodies += (b > 1 ? ", " : "") + model.body_name(b);
    *error = "the model of robot '" + model.robot().name + "' has no body or site '" + std::string(name) +
             "' (bodies: " + bodies + ")";
  }
  return std::nullopt;
}

struct IkSolver::Work {
  std::vector<double> jacp, jacr;  // 3 x nv, row-major (MuJoCo's layout)
  std::vector<double> qvel;
};

IkSolver::IkSolver(BodyModelPtr model) : state_(std::move(model)), work_(std::make_unique<Work>()) {
  const int nv = state_.model()->nv;
  work_->jacp.assign(static_cast<std::size_t>(3 * nv), 0.0);
  work_->jacr.assign(static_cast<std::size_t>(3 * nv), 0.0);
  work_->qvel.assign(static_cast<std::size_t>(nv), 0.0);
}

IkSolver::~IkSolver() = default;

namespace {

// the task errors after a step: the worst pin, the worst target (and CoM), each target's
struct Errors {
  double pin = 0, target = 0, worst = 0;
  std::vector<double> pos, rot;
};

// One solve: the problem prepared from the start pose, the targets and the options, then steps
// until the errors are within the tolerance or stop improving, then the result.
struct IkRun {
  IkRun(BodyState& state, std::vector<double>& jacp, std::vector<double>& jacr, std::vector<double>& qvel,
        const IkOptions& options)
      : state_(state), body(state.body()), m(state.model()), d(state.data()), nv(m->nv), w{jacp, jacr, qvel},
        options(options), keep_feet(options.keep_feet || options.keep_com) {}

  // the problem: start pose, targets in the world frame, pinned bodies, the variables (root dofs,
  // joints with the dofs they move, the ties), their ranges, the support polygon kept
  void prepare(std::span<const double> start, std::span<const IkTarget> targets) {
    // the start pose: root upright at the origin, resting on the ground when feet matter
    if (body.root_qpos() >= 0) state_.set_root({0, 0, 0}, {1, 0, 0, 0});
    state_.set_pose(start);
    if (keep_feet) rest_on_ground(state_);

    // targets into the world frame (the root's frame at the start)
    root = body.root_body();
    const Quat root_q = state_.body_quaternion(root);
    goals.assign(targets.begin(), targets.end());
    for (IkTarget& t : goals) {
      t.position = state_.from_root(t.position);
      if (t.orientation) t.orientation = multiply(root_q, *t.orientation);
    }

    // pinned bodies and where they stay
    pins = options.pinned;
    if (keep_feet)
      for (std::size_t k = 0; k < body.feet().size(); ++k) {
        const int b = body.feet()[k].body;
        if (std::find(options.free_feet.begin(), options.free_feet.end(), b) != options.free_feet.end()) continue;
        pins.push_back(b);
        kept_feet.push_back(static_cast<int>(k));
      }
    std::sort(pins.begin(), pins.end());
    pins.erase(std::unique(pins.begin(), pins.end()), pins.end());
    for (int p : pins) {
      pin_pos.push_back(state_.body_position(p));
      pin_quat.push_back(state_.body_quaternion(p));
    }
    floating = !pins.empty() && body.root_qpos() >= 0;

    // the variables
    if (floating) {
      const int jnt = m->body_jntadr[root];
      for (int k = 0; k < 6; ++k) vars.push_back(Var{-1, {{m->jnt_dofadr[jnt] + k, 1.0}}});
    }
    nj = body.joint_count();
    std::vector<bool> locked(nj, false);
    for (std::size_t i = 0; i < nj && i < options.locked.size(); ++i) locked[i] = options.locked[i];
    std::vector<bool> follower(nj, false), shares(nj, false);
    for (const SharedMotor& s : body.shared_motors()) {
      const auto di = static_cast<std::size_t>(s.dominant), fi = static_cast<std::size_t>(s.follower);
      follower[fi] = true;
      shares[di] = shares[fi] = true;
      if (locked[di] || locked[fi]) locked[di] = locked[fi] = true;
    }
    // the caller's ties, and each variable's range (a dominant keeps its followers within theirs)
    lo.assign(nj, 0.0);
    hi.assign(nj, 0.0);
    for (std::size_t i = 0; i < nj; ++i) {
      lo[i] = body.joint(i).min;
      hi[i] = body.joint(i).max;
    }
    for (const SharedMotor& t : options.ties) {
      if (t.dominant < 0 || t.follower < 0 || t.dominant == t.follower) continue;
      const auto di = static_cast<std::size_t>(t.dominant), fi = static_cast<std::size_t>(t.follower);
      if (di >= nj || fi >= nj || shares[di] || shares[fi] || follower[fi] || follower[di]) continue;
      follower[fi] = true;
      if (locked[di] || locked[fi]) locked[di] = locked[fi] = true;
      const double a = t.sign > 0 ? body.joint(fi).min : -body.joint(fi).max;
      const double b = t.sign > 0 ? body.joint(fi).max : -body.joint(fi).min;
      if (std::max(lo[di], a) <= std::min(hi[di], b)) {
        lo[di] = std::max(lo[di], a);
        hi[di] = std::min(hi[di], b);
      }
      ties.push_back(t);
    }
    for (std::size_t i = 0; i < nj; ++i) {
      if (locked[i] || follower[i]) continue;
      Var v{static_cast<int>(i), {{body.joint(i).dof, static_cast<double>(body.joint(i).sign)}}};
      for (const SharedMotor& s : body.shared_motors())
        if (s.dominant == static_cast<int>(i))
          v.dofs.push_back({body.joint(static_cast<std::size_t>(s.follower)).dof,
                            static_cast<double>(body.joint(static_cast<std::size_t>(s.follower)).sign * s.sign)});
      for (const ModelFollower& f : body.model_followers())
        if (f.leader == static_cast<int>(i)) v.dofs.push_back({f.dof, f.ratio * body.joint(i).sign});
      for (const SharedMotor& t : ties) {
        if (t.dominant != static_cast<int>(i)) continue;
        const auto fi = static_cast<std::size_t>(t.follower);
        v.dofs.push_back({body.joint(fi).dof, static_cast<double>(body.joint(fi).sign * t.sign)});
        for (const ModelFollower& f : body.model_followers())
          if (f.leader == t.follower) v.dofs.push_back({f.dof, f.ratio * body.joint(fi).sign * t.sign});
      }
      vars.push_back(std::move(v));
    }
    n = static_cast<int>(vars.size());

    // the support polygon stays where the kept feet are
    if (options.keep_com && !kept_feet.empty()) {
      SupportOptions only;
      only.only_feet = kept_feet;
      support = support_polygon(state_, only);
    }

    values = state_.pose();
    if (!ties.empty()) {
      apply_ties(values);
      state_.set_pose(values);
    }
    start_values = values;
    rows1 = 6 * static_cast<int>(pins.size());
    int rows2_max = options.keep_com ? 2 : 0;
    for (const IkTarget& t : goals) rows2_max += t.orientation ? 6 : 3;
    j1.resize(rows1, n);
    j2.resize(rows2_max, n);
    e1.resize(rows1);
    e2.resize(rows2_max);

  }

  // the followers take their dominant's value
  void apply_ties(std::vector<double>& v) const {
    for (const SharedMotor& t : ties) {
      const auto di = static_cast<std::size_t>(t.dominant), fi = static_cast<std::size_t>(t.follower);
      v[di] = std::clamp(v[di], lo[di], hi[di]);
      v[fi] = std::clamp(t.sign * v[di], body.joint(fi).min, body.joint(fi).max);
    }
  }

  // a task's Jacobian rows in variable columns
  void columns(const double* jac, int row, MatrixXd& out, int out_row, double scale) const {
    for (int k = 0; k < n; ++k) {
      double sum = 0;
      for (const auto& [dof, c] : vars[static_cast<std::size_t>(k)].dofs) sum += c * jac[row * nv + dof];
      out(out_row, k) = scale * sum;
    }
  }

  // the errors of every task now; with fill, the tasks' Jacobian rows and errors for the next step
  std::pair<Errors, int> measure(bool fill) {
      Errors e;
      // level 1: pins
      for (std::size_t p = 0; p < pins.size(); ++p) {
        const Vec3 x = state_.body_position(pins[p]);
        const Eigen::Vector3d dp(pin_pos[p][0] - x[0], pin_pos[p][1] - x[1], pin_pos[p][2] - x[2]);
        const Eigen::Vector3d dr = rotation_error(pin_quat[p], state_.body_quaternion(pins[p]));
        e.pin = std::max({e.pin, dp.norm(), dr.norm()});
        if (!fill) continue;
        mj_jacBody(m, d, w.jacp.data(), w.jacr.data(), pins[p]);
        const int r = 6 * static_cast<int>(p);
        for (int k = 0; k < 3; ++k) {
          columns(w.jacp.data(), k, j1, r + k, 1.0);
          columns(w.jacr.data(), k, j1, r + 3 + k, 1.0);
        }
        e1.segment<3>(r) = dp;
        e1.segment<3>(r + 3) = dr;
      }
      // level 2: targets, then the centre of mass
      int r = 0;
      for (const IkTarget& t : goals) {
        const Mat3 R = state_.body_rotation(t.body);
        const Vec3 o = state_.body_position(t.body);
        const Vec3 x{o[0] + R[0] * t.point[0] + R[1] * t.point[1] + R[2] * t.point[2],
                     o[1] + R[3] * t.point[0] + R[4] * t.point[1] + R[5] * t.point[2],
                     o[2] + R[6] * t.point[0] + R[7] * t.point[1] + R[8] * t.point[2]};
        const Eigen::Vector3d dp(t.position[0] - x[0], t.position[1] - x[1], t.position[2] - x[2]);
        e.pos.push_back(dp.norm());
        e.target = std::max(e.target, dp.norm());
        Eigen::Vector3d dr = Eigen::Vector3d::Zero();
        if (t.orientation) dr = rotation_error(*t.orientation, state_.body_quaternion(t.body));
        e.rot.push_back(dr.norm());
        e.target = std::max(e.target, dr.norm() * kOrientationWeight);
        if (!fill) continue;
        state_.point_jacobian(t.body, x, w.jacp.data(), t.orientation ? w.jacr.data() : nullptr);
        for (int k = 0; k < 3; ++k) columns(w.jacp.data(), k, j2, r + k, t.weight);
        e2.segment<3>(r) = t.weight * dp;
        r += 3;
        if (t.orientation) {
          const double s = t.weight * kOrientationWeight;
          for (int k = 0; k < 3; ++k) columns(w.jacr.data(), k, j2, r + k, s);
          e2.segment<3>(r) = s * dr;
          r += 3;
        }
      }
      if (options.keep_com && !support.hull.empty()) {
        const Vec3 c = state_.com();
        const double margin = signed_distance(support.hull, {c[0], c[1]});
        if (margin < options.com_margin - options.tolerance) {
          const Point2 goal = pushed_inside(support.hull, {c[0], c[1]}, options.com_margin);
          e.target = std::max(e.target, std::hypot(goal.x - c[0], goal.y - c[1]));
          if (fill) {
            state_.com_jacobian(w.jacp.data());
            columns(w.jacp.data(), 0, j2, r, 1.0);
            columns(w.jacp.data(), 1, j2, r + 1, 1.0);
            e2(r) = goal.x - c[0];
            e2(r + 1) = goal.y - c[1];
            r += 2;
          }
        }
      }
      e.worst = std::max(e.pin, e.target);
      return std::pair{e, r};
  }

  // the step, with joints at a limit that push outwards taken out (at most a few passes):
  // level 1 (pins) by damped least squares, level 2 (targets, CoM) in its null space, the posture
  // in what is left
  VectorXd step_direction(int rows2) const {
    std::vector<bool> blocked(static_cast<std::size_t>(n), false);
    VectorXd dx(n);
    for (int pass = 0; pass < 3; ++pass) {
      MatrixXd a1 = j1, a2 = j2.topRows(rows2);
      for (int k = 0; k < n; ++k)
        if (blocked[static_cast<std::size_t>(k)]) {
          a1.col(k).setZero();
          a2.col(k).setZero();
        }
      dx.setZero();
      MatrixXd null1 = MatrixXd::Identity(n, n);
      if (rows1 > 0) {
        dx = damped_pinv(a1, options.damping) * e1;
        null1 = null_space(a1);
      }
      if (rows2 > 0) {
        const MatrixXd a2n = a2 * null1;
        // damping grows with the error (Levenberg-Marquardt style): far or unreachable targets
        // near a singular (stretched) pose take gradient-like steps instead of wild ones
        const VectorXd e = e2.head(rows2) - a2 * dx;
        const double lambda = std::hypot(options.damping, kErrorDamping * e.norm());
        dx += damped_pinv(a2n, lambda) * e;
      }
      // posture in what is left
      VectorXd posture = VectorXd::Zero(n);
      for (int k = 0; k < n; ++k) {
        const int j = vars[static_cast<std::size_t>(k)].joint;
        if (j >= 0 && !blocked[static_cast<std::size_t>(k)])
          posture(k) = options.posture_gain * (start_values[static_cast<std::size_t>(j)] - values[static_cast<std::size_t>(j)]);
      }
      if (rows1 + rows2 > 0) {
        MatrixXd all(rows1 + rows2, n);
        all << a1, a2;
        dx += null_space(all) * posture;
      } else {
        dx += posture;
      }
      bool more = false;
      for (int k = 0; k < n; ++k) {
        const int j = vars[static_cast<std::size_t>(k)].joint;
        if (j < 0 || blocked[static_cast<std::size_t>(k)]) continue;
        const double v = values[static_cast<std::size_t>(j)];
        const double vmin = lo[static_cast<std::size_t>(j)], vmax = hi[static_cast<std::size_t>(j)];
        if ((v <= vmin + 1e-12 && dx(k) < 0) || (v >= vmax - 1e-12 && dx(k) > 0)) {
          blocked[static_cast<std::size_t>(k)] = true;
          more = true;
        }
      }
      if (!more) break;
      for (int k = 0; k < n; ++k)
        if (blocked[static_cast<std::size_t>(k)]) dx(k) = 0;
    }

    return dx;
  }

  // a trust region, then the step: the root by integration, joints within their limits
  void take_step(VectorXd dx) {
    double scale = 1;
    for (int k = 0; k < n; ++k) {
      const Var& v = vars[static_cast<std::size_t>(k)];
      const double limit = v.joint >= 0 || k >= 3 ? options.max_step : kMaxRootTranslation;
      if (std::fabs(dx(k)) * scale > limit) scale = limit / std::fabs(dx(k));
    }
    dx *= scale;
    if (floating) {
      std::fill(w.qvel.begin(), w.qvel.end(), 0.0);
      for (int k = 0; k < 6; ++k) w.qvel[static_cast<std::size_t>(vars[static_cast<std::size_t>(k)].dofs[0].first)] = dx(k);
      mj_integratePos(m, d->qpos, w.qvel.data(), 1.0);
    }
    for (int k = 0; k < n; ++k) {
      const int j = vars[static_cast<std::size_t>(k)].joint;
      if (j < 0) continue;
      const auto ji = static_cast<std::size_t>(j);
      values[ji] = std::clamp(values[ji] + dx(k), lo[ji], hi[ji]);
    }
    apply_ties(values);
    state_.set_pose(values);
  }

  // the result: the pose reached (the best seen when the solve did not converge) and its errors
  IkResult finish(IkResult result, const std::vector<double>& best_values, const std::vector<double>& best_qpos, Errors last) {
    if (!result.converged) {
      values = best_values;
      std::copy(best_qpos.begin(), best_qpos.end(), d->qpos);
      state_.update();
      last = measure(false).first;
    }
    result.pose = state_.pose();
    result.position_errors = last.pos;
    result.orientation_errors = last.rot;
    result.error = 0;
    for (double e : last.pos) result.error = std::max(result.error, e);
    result.pin_error = last.pin;
    if (options.keep_com) {
      const Vec3 c = state_.com();
      result.com_margin = signed_distance(support.hull, {c[0], c[1]});
    }
    return result;
  }

  BodyState& state_;
  const BodyModel& body;
  const mjModel* m;
  mjData* d;
  const int nv;
  struct Scratch {
    std::vector<double>& jacp;  // 3 x nv, row-major (MuJoCo's layout)
    std::vector<double>& jacr;
    std::vector<double>& qvel;
  } w;
  const IkOptions& options;
  const bool keep_feet;
  // the problem
  int root = 0;
  std::vector<IkTarget> goals;  // in the world frame
  std::vector<int> pins;        // pinned bodies (and the kept feet), where they stay
  std::vector<int> kept_feet;   // indices into feet(): the feet that keep their place
  std::vector<Vec3> pin_pos;
  std::vector<Quat> pin_quat;
  bool floating = false;        // the root moves (its 6 variables first)
  std::vector<Var> vars;
  std::size_t nj = 0;
  std::vector<SharedMotor> ties;  // the caller's
  std::vector<double> lo, hi;     // each joint variable's range
  int n = 0;                      // variables
  SupportPolygon support;         // where the kept feet are
  std::vector<double> values, start_values;
  int rows1 = 0;
  MatrixXd j1, j2;
  VectorXd e1, e2;
};

}  // namespace

IkResult IkSolver::solve(std::span<const double> start, std::span<const IkTarget> targets, const IkOptions& options) {
  IkRun run(state_, work_->jacp, work_->jacr, work_->qvel, options);
  run.prepare(start, targets);
  IkResult result;
  // the best pose seen: pins first, then targets
  std::vector<double> best_values = run.values, best_qpos(state_.qpos().begin(), state_.qpos().end());
  double best_score = INFINITY;
  int since_better = 0;
  Errors last;
  for (int it = 0;; ++it) {
    auto [err, rows2] = run.measure(true);
    last = err;
    const double score = 1e3 * err.pin + err.target;
    if (score < best_score - 1e-9) {
      best_score = score;
      best_values = run.values;
      best_qpos.assign(state_.qpos().begin(), state_.qpos().end());
      since_better = 0;
    } else {
      ++since_better;
    }
    result.iterations = it;
    if (err.worst <= options.tolerance) {
      result.converged = true;
      break;
    }
    if (it >= options.max_iterations || since_better >= kStallIterations || run.n == 0) break;
    run.take_step(run.step_direction(rows2));
  }
  return run.finish(result, best_values, best_qpos, last);
}

}  // namespace kme::body
