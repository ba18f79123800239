// analysis.cpp - the checks along the resolved trajectory, sample by sample, gathered into
// interval findings.
#include "kme/analysis/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>

#include "kme/analysis/fixed_feet.hpp"
#include "kme/body/balance.hpp"
#include "kme/interpolation/trajectory.hpp"
#include "kme/numbers.hpp"

namespace kme::analysis {

namespace {

std::string mm(double metres) { return format_fixed(metres * 1000, 1) + " mm"; }
std::string secs(double t) { return format_fixed(t, 2) + " s"; }

// consecutive samples that break a limit: where it starts, ends and is worst
struct Interval {
  bool open = false;
  double start = 0, end = 0;
  double worst = 0, worst_time = 0;  // worst by `score` (larger is worse)
  double score = -INFINITY;
  double value = 0;  // the value at the worst sample
  int a = -1, b = -1;  // extra detail (geoms)
};

class Intervals {
 public:
  // a sample at time t breaking the limit with a badness `score` (larger is worse) and `value`
  void hit(long key, double t, double score, double value, int a = -1, int b = -1) {
    Interval& i = open_[key];
    if (!i.open) i = Interval{true, t, t, 0, t, -INFINITY, 0};
    i.end = t;
    if (score > i.score) {
      i.score = score;
      i.worst_time = t;
      i.value = value;
      i.a = a;
      i.b = b;
    }
    touched_.push_back(key);
  }
  // after each sample: intervals not hit by it are closed
  template <class Done>
  void next_sample(Done&& done) {
    for (auto it = open_.begin(); it != open_.end();) {
      if (std::find(touched_.begin(), touched_.end(), it->first) == touched_.end()) {
        done(it->first, it->second);
        it = open_.erase(it);
      } else {
        ++it;
      }
    }
    touched_.clear();
  }
  template <class Done>
  void finish(Done&& done) {
    for (auto& [key, i] : open_) done(key, i);
    open_.clear();
  }

 private:
  std::map<long, Interval> open_;
  std::vector<long> touched_;
};

// the pose a time belongs to: the one its transition leads to (the first pose at the start)
int pose_at(const Trajectory& traj, double t) {
  if (traj.segments() == 0 || t <= 1e-12) return 0;
  std::size_t s = traj.segment_at(t - 1e-9);
  if (s >= traj.segments()) s = traj.segments() - 1;
  return static_cast<int>(traj.segment(s).pose);
}

std::string pose_words(const Motion& motion, int p) {
  if (p < 0 || static_cast<std::size_t>(p) >= motion.poses.size()) return "";
  const std::string number = "pose " + std::to_string(p + 1);
  const auto& name = motion.poses[static_cast<std::size_t>(p)].name;
  return number + (name.empty() || name == number ? "" : " '" + name + "'");
}

// the stall torque a joint is checked against (else its effort), and its nominal one
double peak_torque_limit(const Joint& j) { return j.stall_torque > 0 ? j.stall_torque : j.max_effort; }

}  // namespace

bool AnalysisReport::ran_check(FindingKind k) const { return std::find(ran.begin(), ran.end(), k) != ran.end(); }

std::size_t AnalysisReport::finding_count() const {
  std::size_t n = findings.size();
  for (const FoldedFindings& f : folded) n += f.count;
  return n;
}

std::vector<double> max_accelerations(const body::BodyModelPtr& model) {
  const RobotDescription& robot = model->robot();
  FixedFeetDynamics dyn(model);
  const auto inertia = dyn.joint_inertia();
  std::vector<double> out(robot.size(), 0.0);
  for (std::size_t j = 0; j < robot.size(); ++j) {
    const Joint& joint = robot.joints[j];
    const double torque = peak_torque_limit(joint);
    if (joint.max_acceleration > 0)
      out[j] = joint.max_acceleration;
    else if (torque > 0 && j < inertia.size() && inertia[j] > 0)
      out[j] = torque / inertia[j];
  }
  return out;
}

namespace {

// the findings of the checks asked for into the report, kept ones sorted by time, then kind
void take_findings(AnalysisReport& report, FindingList& list, const std::function<bool(FindingKind)>& wants) {
  for (Finding& f : list.kept())
    if (wants(f.kind)) report.findings.push_back(std::move(f));
  for (const FoldedFindings& f : list.folded())
    if (wants(f.kind)) report.folded.push_back(f);
  std::stable_sort(report.findings.begin(), report.findings.end(), [](const Finding& x, const Finding& y) {
    return x.time != y.time ? x.time < y.time : static_cast<int>(x.kind) < static_cast<int>(y.kind);
  });
}

// One analysis of one motion: the kinematic checks (libkme), then the body checks sample by
// sample, each check a method over the state they share (the trajectory, the intervals open, the
// findings found); run() calls them in turn.
class Analysis {
 public:
  Analysis(const Motion& motion, const RobotDescription& robot, const body::BodyModelPtr& model, const AnalysisOptions& o)
      : motion_(motion), robot_(robot), model_(model), o_(o), list_(o.kept_per_group), n_(robot.size()) {}

  AnalysisReport run() {
    // (at most 10 kHz: a servo loop's rate; more only multiplies the samples)
    rate_ = o_.check.rate > 0 && std::isfinite(o_.check.rate) ? std::min(o_.check.rate, 10000.0) : 100.0;
    report_.rate = rate_;
    kinematic_checks();
    resolve_trajectory();
    if (prepare_body_checks()) {
      for (std::size_t i = 0; i < samples_; ++i) sample(i);
      finish_body_checks();
    }
    take_findings(report_, list_, [this](FindingKind k) { return wants(k); });
    return std::move(report_);
  }

 private:
  bool wants(FindingKind k) const {
    return o_.kinds.empty() || std::find(o_.kinds.begin(), o_.kinds.end(), k) != o_.kinds.end();
  }

  // ---- kinematic checks (libkme) ----
  void kinematic_checks() {
    CheckOptions c = o_.check;
    c.rate = rate_;
    c.check_limits = wants(FindingKind::limit);
    c.check_times = wants(FindingKind::time);
    c.check_speed = o_.check.check_speed && (wants(FindingKind::velocity) || wants(FindingKind::time));
    c.check_acceleration = wants(FindingKind::acceleration);
    if (c.check_acceleration && model_) c.max_acceleration = max_accelerations(model_);
    report_.max_acceleration.assign(n_, 0.0);
    for (std::size_t j = 0; j < n_; ++j)
      report_.max_acceleration[j] = robot_.joints[j].max_acceleration > 0 ? robot_.joints[j].max_acceleration
                                    : j < c.max_acceleration.size()      ? c.max_acceleration[j]
                                                                         : 0.0;
    check_findings(motion_, robot_, c, list_);
    for (FindingKind k : {FindingKind::limit, FindingKind::velocity, FindingKind::time})
      if (wants(k) && (k != FindingKind::velocity || o_.check.check_speed)) report_.ran.push_back(k);
    if (wants(FindingKind::acceleration)) {
      const bool any = std::any_of(report_.max_acceleration.begin(), report_.max_acceleration.end(), [](double a) { return a > 0; });
      if (any)
        report_.ran.push_back(FindingKind::acceleration);
      else
        report_.notes.push_back("acceleration not checked: no joint has a maxAcceleration, and without a physics model "
                                "none can be derived from its torque and inertia");
    }
  }

  // the trajectory the robot is commanded, and how many samples of it the body checks take
  void resolve_trajectory() {
    ResolveOptions ro;
    ro.start = o_.check.start_pose;
    ro.approach_scale = 1.0;
    traj_ = resolve(motion_, joint_limits(robot_), ro);
    report_.duration = traj_.duration();
    // the body checks sample at the control rate, up to a day of motion (the longest kme-server
    // plays); a longer (or endless) one is sampled that far and said so, never an overflowing count
    constexpr double longest = 24.0 * 3600.0;
    const double checked = std::isfinite(traj_.duration()) ? std::min(traj_.duration(), longest) : longest;
    samples_ = static_cast<std::size_t>(std::ceil(checked * rate_ - 1e-9)) + 1;
    report_.samples = samples_;
    if (!(traj_.duration() <= longest))
      report_.notes.push_back("the motion lasts " +
                              (std::isfinite(traj_.duration()) ? format_fixed(traj_.duration(), 0) + " s" : std::string("forever")) +
                              ": its first 24 h are checked (kme-server plays no longer motion)");
  }

  // which body checks can run on this model (each one not run says why); false: none
  bool prepare_body_checks() {
    const bool body_checks = wants(FindingKind::collision) || wants(FindingKind::balance) || wants(FindingKind::zmp) ||
                             wants(FindingKind::torque);
    if (!model_ && body_checks)
      report_.notes.push_back("collision, balance, zmp and torque not checked: robot " + robot_.name +
                              (robot_.model_file.empty() ? " has no physics model (<model> in its description)"
                                                         : "'s physics model did not load"));
    if (!model_ || !body_checks) return false;
    free_root_ = model_->root_qpos() >= 0;
    const bool has_feet = !model_->feet().empty();
    do_balance_ = wants(FindingKind::balance) && free_root_ && has_feet;
    do_zmp_ = wants(FindingKind::zmp) && free_root_ && has_feet;
    do_torque_ = wants(FindingKind::torque);
    if ((wants(FindingKind::balance) || wants(FindingKind::zmp)) && !(free_root_ && has_feet))
      report_.notes.push_back(std::string("balance and zmp not checked: the robot ") +
                              (free_root_ ? "has no feet in its model" : "is fixed to the world (no free root)"));
    if (do_torque_ && free_root_ && !has_feet) {
      report_.notes.push_back("torque not checked: the robot floats (a free root) and has no feet to stand on");
      do_torque_ = false;
    }
    peak_limit_.assign(n_, 0.0);
    nominal_.assign(n_, 0.0);
    if (do_torque_) {
      bool any = false;
      for (std::size_t j = 0; j < n_; ++j) {
        peak_limit_[j] = peak_torque_limit(robot_.joints[j]);
        nominal_[j] = o_.torque == TorqueLimit::nominal ? robot_.joints[j].nominal_torque : 0.0;
        any = any || peak_limit_[j] > 0;
      }
      if (!any) {
        report_.notes.push_back("torque not checked: the description gives no joint a stallTorque or maxEffort");
        do_torque_ = false;
      }
    }
    if (wants(FindingKind::collision)) {
      collision_.emplace(model_);
      for (const ExcludedPair& e : collision_->excluded())
        report_.excluded.push_back({model_->body_name(e.body1), model_->body_name(e.body2), e.reason});
      report_.ran.push_back(FindingKind::collision);
    }
    if (do_balance_) report_.ran.push_back(FindingKind::balance);
    if (do_zmp_) report_.ran.push_back(FindingKind::zmp);
    if (do_torque_) report_.ran.push_back(FindingKind::torque);
    if (do_zmp_ || do_torque_) dynamics_.emplace(model_);
    q_.assign(n_, 0.0);
    v_.assign(n_, 0.0);
    a_.assign(n_, 0.0);
    no_torque_.assign(n_, 0.0);
    state_.emplace(model_);
    if (o_.keep_series) report_.series = {};
    // sustained torque: the RMS over a sliding window of the last `window` samples (a ring of
    // their torques, not every sample's); after the end the last pose is held for one window
    do_rms_ = do_torque_ && o_.torque == TorqueLimit::nominal;
    window_ = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(o_.torque_window * rate_)));
    ring_.assign(do_rms_ ? window_ * n_ : 0, 0.0);
    rms_sum_.assign(n_, 0.0);
    rms_worst_.assign(n_, Interval{});
    rms_in_.assign(n_, 0);
    return true;
  }

  // ---- body checks, sample by sample ----
  void sample(std::size_t i) {
    const double t = static_cast<double>(i) / rate_;
    const bool off = off_feet(t);
    last_off_ = off;
    off_samples_ += off ? 1 : 0;
    traj_.value(t, q_);
    traj_.derivative(t, 1, v_);
    traj_.derivative(t, 2, a_);
    state_->set_pose(q_);
    body::Balance bal;
    if (free_root_) {
      body::Stance st = body::stand(*state_, stance_);
      stance_ = st.foot;
      bal = std::move(st.balance);
    }
    double com_margin = NAN, zmp_margin = NAN;
    if (collision_) check_collision(t);
    if (do_balance_) com_margin = check_balance(t, bal, off);
    if (dynamics_) {
      dynamics_->compute(*state_, bal.support, v_, a_, dyn_);
      if (do_zmp_) zmp_margin = check_zmp(t, off);
      if (do_torque_) check_torque(i, t, off);
    }
    if (o_.keep_series) {
      report_.series.time.push_back(t);
      report_.series.com_margin.push_back(com_margin);
      report_.series.zmp_margin.push_back(zmp_margin);
      if (do_torque_) report_.series.torque.insert(report_.series.torque.end(), dyn_.torque.begin(), dyn_.torque.end());
    }
  }

  // collisions are grouped by the chains they are in (LArm with RArm: one finding), naming the
  // deepest pair and the others
  int group_of(int body) const {
    const int chain = model_->chain_of_body(body);
    return chain >= 0 ? 0x8000 + chain : body;
  }
  void check_collision(double t) {
    collision_->find(*state_, o_.clearance, contacts_);
    for (const BodyContact& bc : contacts_) {
      const int x = group_of(bc.body1), y = group_of(bc.body2);
      const long key = (static_cast<long>(std::min(x, y)) << 16) | std::max(x, y);
      collide_.hit(key, t, -bc.distance, bc.distance, (bc.body1 << 16) | bc.body2, (bc.geom1 << 16) | bc.geom2);
      auto& pairs = collision_pairs_[key];
      if (std::find(pairs.begin(), pairs.end(), std::pair{bc.body1, bc.body2}) == pairs.end()) pairs.emplace_back(bc.body1, bc.body2);
    }
    collide_.next_sample([this](long key, const Interval& i) { close_collision(key, i); });
  }
  double check_balance(double t, const body::Balance& bal, bool off) {
    if (!off && !(bal.margin >= o_.margin)) balance_.hit(0, t, -bal.margin, bal.margin);
    balance_.next_sample([this](long, const Interval& i) { close_balance(FindingKind::balance, i); });
    return off ? NAN : bal.margin;
  }
  double check_zmp(double t, bool off) {
    const double margin = off ? NAN : dyn_.normal_force > 0 ? dyn_.zmp_margin : -INFINITY;
    if (!off && !(margin >= o_.zmp_margin)) zmp_.hit(0, t, -margin, margin);
    zmp_.next_sample([this](long, const Interval& i) { close_balance(FindingKind::zmp, i); });
    return margin;
  }
  void check_torque(std::size_t i, double t, bool off) {
    for (std::size_t j = 0; j < n_ && !off; ++j) {
      const double tau = dyn_.torque[j];
      if (peak_limit_[j] > 0 && std::fabs(tau) > peak_limit_[j]) {
        const bool holding = std::fabs(v_[j]) < 1e-3 && std::fabs(a_[j]) < 1e-2;
        peak_.hit(static_cast<long>(j), t, std::fabs(tau) / peak_limit_[j], tau, holding ? 1 : 0);
      }
    }
    peak_.next_sample([this](long key, const Interval& iv) { close_peak(key, iv); });
    if (do_rms_) rms_step(i, off ? no_torque_ : dyn_.torque);
  }

  // the intervals still open at the end, the RMS window over the held last pose, the off-feet note
  void finish_body_checks() {
    collide_.finish([this](long key, const Interval& i) { close_collision(key, i); });
    balance_.finish([this](long, const Interval& i) { close_balance(FindingKind::balance, i); });
    zmp_.finish([this](long, const Interval& i) { close_balance(FindingKind::zmp, i); });
    peak_.finish([this](long key, const Interval& i) { close_peak(key, i); });
    if (do_rms_) {
      const std::vector<double> last = last_off_ ? no_torque_ : dyn_.torque;  // the last sample's: the last pose held
      for (std::size_t s = samples_; s < samples_ + window_ - 1; ++s) rms_step(s, last);
      for (std::size_t j = 0; j < n_; ++j)
        if (rms_in_[j]) rms_report(j);
    }
    if (off_samples_ > 0 && (do_balance_ || do_zmp_ || do_torque_)) {
      std::string spans;
      for (const auto& span : o_.off_feet) {
        if (span[0] >= traj_.duration() + 1e-9) break;
        spans += (spans.empty() ? "" : ", ") + format_fixed(span[0], 2) + "-" + format_fixed(std::min(span[1], traj_.duration()), 2) + " s";
      }
      const double off_time = std::min(static_cast<double>(off_samples_ - 1) / rate_, traj_.duration());
      report_.notes.push_back("balance, zmp and torque not judged for " + format_fixed(off_time, 2) + " of " +
                              format_fixed(traj_.duration(), 2) + " s, where " +
                              (o_.off_feet_source.empty() ? std::string("a physics run") : o_.off_feet_source) +
                              " found the robot off its feet (lying, sitting or kneeling): " + spans);
    }
  }

  // where the robot does not stand on its feet (from a physics run): no balance, ZMP or torque there
  bool off_feet(double t) {
    while (off_at_ < o_.off_feet.size() && t >= o_.off_feet[off_at_][1]) ++off_at_;
    return off_at_ < o_.off_feet.size() && t >= o_.off_feet[off_at_][0];
  }

  // ---- findings ----
  void add(Finding f) {
    f.pose = pose_at(traj_, f.time);
    f.line = f.pose >= 0 && static_cast<std::size_t>(f.pose) < motion_.poses.size()
                 ? motion_.poses[static_cast<std::size_t>(f.pose)].source_line
                 : 0;
    list_.add(std::move(f));
  }
  std::string where(double t) const {
    const std::string p = pose_words(motion_, pose_at(traj_, t));
    return "at " + secs(t) + (p.empty() ? "" : " (" + p + ")");
  }
  static std::string span(const Interval& i) {
    return i.end > i.start ? "; from " + secs(i.start) + " to " + secs(i.end) : std::string();
  }

  void close_collision(long key, const Interval& i) {
    const int b1 = i.a >> 16, b2 = i.a & 0xffff;
    const int g1 = i.b >> 16, g2 = i.b & 0xffff;
    const mjModel* m = model_->model();
    std::string others;
    for (const auto& [x, y] : collision_pairs_[key])
      if (x != b1 || y != b2) others += (others.empty() ? "" : ", ") + model_->body_name(x) + " / " + model_->body_name(y);
    collision_pairs_.erase(key);
    Finding f;
    f.kind = FindingKind::collision;
    f.time = i.worst_time;
    f.start = i.start;
    f.end = i.end;
    f.subject = model_->body_name(b1) + " / " + model_->body_name(b2);
    f.value = i.value;
    f.limit = o_.clearance;
    f.unit = "m";
    auto geom = [&](int g) {
      const char* name = g >= 0 ? mj_id2name(m, mjOBJ_GEOM, g) : nullptr;
      return name ? std::string(name) : "geom " + std::to_string(g);
    };
    f.message = model_->body_name(b1) + " and " + model_->body_name(b2) +
                (i.value < 0 ? " collide, " + mm(-i.value) + " deep" : " come within " + mm(i.value) + " (clearance " + mm(o_.clearance) + ")") +
                " " + where(i.worst_time) + span(i) + " (geoms " + geom(g1) + ", " + geom(g2) + ")" +
                (others.empty() ? "" : "; also " + others);
    f.fix = "move them apart at " + pose_words(motion_, pose_at(traj_, i.worst_time)) +
            ", or add a pose before it that goes round";
    f.group = "collision " + f.subject;
    f.summary = model_->body_name(b1) + " and " + model_->body_name(b2) +
                (o_.clearance > 0 ? " come within " + mm(o_.clearance) : " collide");
    add(std::move(f));
  }

  void close_balance(FindingKind kind, const Interval& i) {
    Finding f;
    f.kind = kind;
    f.time = i.worst_time;
    f.start = i.start;
    f.end = i.end;
    f.value = i.value;
    f.limit = kind == FindingKind::balance ? o_.margin : o_.zmp_margin;
    f.unit = "m";
    const char* what = kind == FindingKind::balance ? "the centre of mass" : "the ZMP";
    if (!std::isfinite(i.value))
      f.message = std::string(kind == FindingKind::balance ? "no foot is on the ground" : "the feet would leave the ground (the motion pulls the robot up)") +
                  " " + where(i.worst_time) + span(i);
    else if (i.value < 0)
      f.message = std::string(what) + " is " + mm(-i.value) + " outside the support polygon " + where(i.worst_time) + span(i) +
                  (kind == FindingKind::balance ? " (statically the robot falls)" : " (the robot tips over its foot edge)");
    else
      f.message = std::string(what) + " is only " + mm(i.value) + " inside the support polygon (margin " + mm(f.limit) + ") " +
                  where(i.worst_time) + span(i);
    f.fix = kind == FindingKind::balance
                ? "keep the CoM over the feet at " + pose_words(motion_, pose_at(traj_, i.worst_time)) + " (kme ik --keep-com)"
                : "slow the transition down (kme fix --stretch) or move the CoM less abruptly";
    f.group = kind == FindingKind::balance ? "balance" : "zmp";
    f.summary = std::string(what) + " is " + (f.limit > 0 ? "less than " + mm(f.limit) + " inside" : "outside") +
                " the support polygon";
    add(std::move(f));
  }

  void close_peak(long key, const Interval& i) {
    const auto j = static_cast<std::size_t>(key);
    const Joint& joint = robot_.joints[j];
    Finding f;
    f.kind = FindingKind::torque;
    f.time = i.worst_time;
    f.start = i.start;
    f.end = i.end;
    f.subject = joint.name;
    f.joint = static_cast<int>(j);
    f.value = i.value;
    f.limit = peak_limit_[j];
    f.unit = "N m";
    const bool stall = joint.stall_torque > 0;
    f.message = joint.name + " needs " + format_fixed(std::fabs(i.value), 2) + " N m " + where(i.worst_time) + span(i) +
                "; its " + (stall ? "stall torque" : "effort (no stall torque in the description)") + " is " +
                format_fixed(f.limit, 2) + " N m";
    // static when the joint hardly moves there: a longer transition would not help
    const bool holding = i.a == 1;
    f.fix = holding ? "change the pose: holding it needs more than the motor gives"
                    : "lengthen the transition (kme fix --stretch)";
    f.group = "torque " + joint.name;
    f.summary = joint.name + " needs more than its " + (stall ? "stall torque" : "effort") + " (" + format_fixed(f.limit, 2) + " N m)";
    add(std::move(f));
  }

  void rms_report(std::size_t j) {
    const Interval& worst = rms_worst_[j];
    const Joint& joint = robot_.joints[j];
    Finding f;
    f.kind = FindingKind::torque;
    f.time = worst.worst_time;
    f.start = worst.start;
    f.end = worst.end;
    f.subject = joint.name;
    f.joint = static_cast<int>(j);
    f.value = worst.value;
    f.limit = nominal_[j];
    f.unit = "N m";
    const bool after_end = worst.worst_time > traj_.duration() + 0.5 / rate_;
    const double shown = std::min(worst.worst_time, traj_.duration());
    f.time = shown;
    f.message = joint.name + " needs " + format_fixed(worst.value, 2) + " N m RMS over " + format_double(o_.torque_window) +
                " s " + (after_end ? "holding the last pose" : "ending " + where(worst.worst_time)) +
                "; its nominal (sustained) torque is " + format_fixed(nominal_[j], 2) + " N m: the motor heats up";
    f.fix = after_end ? "end in a pose that needs less torque to hold (e.g. straighter legs)"
                      : "shorten the time spent there or choose a pose that needs less torque";
    f.start = std::min(f.start, traj_.duration());
    f.end = std::min(f.end, traj_.duration());
    f.group = "torque rms " + joint.name;
    f.summary = joint.name + " needs more than its nominal torque (" + format_fixed(nominal_[j], 2) + " N m RMS over " +
                format_double(o_.torque_window) + " s)";
    add(std::move(f));
  }

  // sample s (s >= samples: the hold) with the joints' torques `tau`
  void rms_step(std::size_t s, const std::vector<double>& tau) {
    double* slot = ring_.data() + (s % window_) * n_;  // sample s - window's torques, until overwritten here
    const std::size_t count = std::min(s + 1, window_);
    const double t = static_cast<double>(s) / rate_;
    for (std::size_t j = 0; j < n_; ++j) {
      const double x = tau[j], y = slot[j];
      slot[j] = x;
      if (!(nominal_[j] > 0)) continue;
      double& sum = rms_sum_[j];
      sum += x * x;
      if (s >= window_) sum -= y * y;
      const double rms = std::sqrt(std::max(0.0, sum) / static_cast<double>(count));
      // only full windows count (a motion shorter than the window counts with its hold)
      const bool over = s + 1 >= window_ && rms > nominal_[j];
      Interval& worst = rms_worst_[j];
      if (over) {
        if (!rms_in_[j]) worst = Interval{true, t, t, 0, t, -INFINITY, 0};
        rms_in_[j] = 1;
        worst.end = t;
        if (rms > worst.score) {
          worst.score = rms;
          worst.value = rms;
          worst.worst_time = t;
        }
      } else if (rms_in_[j]) {
        rms_report(j);
        rms_in_[j] = 0;
      }
    }
  }

  // what the analysis is of
  const Motion& motion_;
  const RobotDescription& robot_;
  const body::BodyModelPtr& model_;
  const AnalysisOptions& o_;
  AnalysisReport report_;
  FindingList list_;  // of each group the first kept_per_group whole, the rest folded, as found
  const std::size_t n_;
  double rate_ = 100.0;
  Trajectory traj_;
  std::size_t samples_ = 0;
  // the body checks that run, and what they share
  bool free_root_ = false, do_balance_ = false, do_zmp_ = false, do_torque_ = false, do_rms_ = false;
  std::vector<double> peak_limit_, nominal_;
  std::optional<SelfCollision> collision_;
  std::optional<FixedFeetDynamics> dynamics_;
  std::optional<body::BodyState> state_;
  std::vector<double> q_, v_, a_, no_torque_;
  std::vector<BodyContact> contacts_;
  DynamicsResult dyn_;
  int stance_ = -1;  // the foot the previous sample stood on
  Intervals collide_, balance_, zmp_, peak_;
  std::map<long, std::vector<std::pair<int, int>>> collision_pairs_;
  // the RMS window
  std::size_t window_ = 1;
  std::vector<double> ring_, rms_sum_;
  std::vector<Interval> rms_worst_;
  std::vector<char> rms_in_;
  // off the feet
  std::size_t off_at_ = 0, off_samples_ = 0;
  bool last_off_ = false;
};

AnalysisReport run(const Motion& motion, const RobotDescription& robot, const body::BodyModelPtr& model,
                   const AnalysisOptions& o) {
  return Analysis(motion, robot, model, o).run();
}

}  // namespace

AnalysisReport analyze(const Motion& motion, const body::BodyModelPtr& model, const AnalysisOptions& options) {
  return run(motion, model->robot(), model, options);
}

AnalysisReport analyze(const Motion& motion, const RobotDescription& robot, const AnalysisOptions& options) {
  body::BodyModelPtr model;
  std::string error;
  if (!robot.model_file.empty()) model = body::BodyModel::load(robot, &error);
  AnalysisReport report = run(motion, robot, model, options);
  if (!model && !robot.model_file.empty()) report.notes.push_back(error);
  return report;
}

}  // namespace kme::analysis
