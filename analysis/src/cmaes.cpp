// The CMA-ES of cmaes.hpp: Hansen, "The CMA Evolution Strategy: A Tutorial" (2016), the default
// strategy parameters of its Table 1, without negative weights.
#include "kme/analysis/cmaes.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace kme::analysis {

int cmaes_default_lambda(int n) { return 4 + static_cast<int>(std::floor(3.0 * std::log(std::max(1, n)))); }

Cmaes::Cmaes(const Eigen::VectorXd& x0, const CmaesOptions& o)
    : n_(static_cast<int>(x0.size())), lower_(o.lower), upper_(o.upper), sigma_(o.sigma), rng_(o.seed) {
  lambda_ = o.lambda > 1 ? o.lambda : cmaes_default_lambda(n_);
  mean_ = into_bounds(x0);
  best_x_ = mean_;
  pc_ = Eigen::VectorXd::Zero(n_);
  ps_ = Eigen::VectorXd::Zero(n_);
  c_ = Eigen::MatrixXd::Identity(n_, n_);
  b_ = Eigen::MatrixXd::Identity(n_, n_);
  inv_sqrt_c_ = Eigen::MatrixXd::Identity(n_, n_);
  d_ = Eigen::VectorXd::Ones(n_);
  set_parameters();
}

// the recombination weights and learning rates for n and lambda
void Cmaes::set_parameters() {
  const double n = n_;
  mu_ = lambda_ / 2;
  weights_.resize(mu_);
  for (int i = 0; i < mu_; ++i) weights_(i) = std::log((lambda_ + 1) / 2.0) - std::log(i + 1.0);
  weights_ /= weights_.sum();
  mueff_ = 1.0 / weights_.squaredNorm();
  cc_ = (4 + mueff_ / n) / (n + 4 + 2 * mueff_ / n);
  cs_ = (mueff_ + 2) / (n + mueff_ + 5);
  c1_ = 2 / ((n + 1.3) * (n + 1.3) + mueff_);
  cmu_ = std::min(1 - c1_, 2 * (mueff_ - 2 + 1 / mueff_) / ((n + 2) * (n + 2) + mueff_));
  damps_ = 1 + 2 * std::max(0.0, std::sqrt((mueff_ - 1) / (n + 1)) - 1) + cs_;
  chi_n_ = std::sqrt(n) * (1 - 1 / (4 * n) + 1 / (21 * n * n));
}

// a point mirrored at the bounds until inside (a coordinate beyond a whole range lands by modulo)
Eigen::VectorXd Cmaes::into_bounds(Eigen::VectorXd x) const {
  if (lower_.size() != n_ || upper_.size() != n_) return x;
  for (int i = 0; i < n_; ++i) {
    const double lo = lower_(i), hi = upper_(i), w = hi - lo;
    if (!(w > 0)) {
      x(i) = lo;
      continue;
    }
    double t = std::fmod(x(i) - lo, 2 * w);
    if (t < 0) t += 2 * w;
    x(i) = t <= w ? lo + t : hi - (t - w);
    x(i) = std::clamp(x(i), lo, hi);
  }
  return x;
}

const std::vector<Eigen::VectorXd>& Cmaes::ask() {
  if (asked_) return candidates_;
  candidates_.clear();
  Eigen::VectorXd z(n_);
  for (int k = 0; k < lambda_; ++k) {
    for (int i = 0; i < n_; ++i) z(i) = normal_(rng_);
    candidates_.push_back(into_bounds(mean_ + sigma_ * (b_ * d_.cwiseProduct(z))));
  }
  asked_ = true;
  return candidates_;
}

// B and D of C = B D^2 B^T, and C^-1/2 (C kept symmetric, D above a floor)
void Cmaes::decompose() {
  c_ = 0.5 * (c_ + c_.transpose()).eval();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(c_);
  b_ = eig.eigenvectors();
  d_ = eig.eigenvalues().cwiseMax(1e-20).cwiseSqrt();
  inv_sqrt_c_ = b_ * d_.cwiseInverse().asDiagonal() * b_.transpose();
}

void Cmaes::tell(const std::vector<double>& values) {
  if (!asked_ || values.size() != candidates_.size()) return;
  // rank the candidates, NaN last, ties by the order asked
  std::vector<double> f(values);
  for (auto& v : f)
    if (std::isnan(v)) v = std::numeric_limits<double>::infinity();
  std::vector<int> order(static_cast<std::size_t>(lambda_));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return f[static_cast<std::size_t>(a)] < f[static_cast<std::size_t>(b)]; });
  evaluations_ += lambda_;
  const auto first = static_cast<std::size_t>(order.front());
  if (f[first] < best_f_) {
    best_f_ = f[first];
    best_x_ = candidates_[first];
  }

  // the new mean: the weighted best mu (their steps taken as the bounded points give them)
  const Eigen::VectorXd old = mean_;
  Eigen::MatrixXd y(n_, mu_);
  for (int i = 0; i < mu_; ++i) y.col(i) = (candidates_[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])] - old) / sigma_;
  const Eigen::VectorXd yw = y * weights_;
  mean_ = old + sigma_ * yw;

  // evolution paths
  ps_ = (1 - cs_) * ps_ + std::sqrt(cs_ * (2 - cs_) * mueff_) * (inv_sqrt_c_ * yw);
  const double gens = generation_ + 1;
  const double hsig_norm = ps_.norm() / std::sqrt(1 - std::pow(1 - cs_, 2 * gens)) / chi_n_;
  const bool hsig = hsig_norm < 1.4 + 2 / (n_ + 1.0);
  pc_ = (1 - cc_) * pc_ + (hsig ? std::sqrt(cc_ * (2 - cc_) * mueff_) : 0.0) * yw;

  // covariance: rank-one and rank-mu
  const double lost = hsig ? 0.0 : c1_ * cc_ * (2 - cc_);
  c_ = (1 - c1_ - cmu_ + lost) * c_ + c1_ * pc_ * pc_.transpose() + cmu_ * y * weights_.asDiagonal() * y.transpose();

  // step size, bounded so a run of bad luck cannot blow it up
  sigma_ *= std::exp(std::min(1.0, (cs_ / damps_) * (ps_.norm() / chi_n_ - 1)));
  decompose();
  ++generation_;
  asked_ = false;
}

}  // namespace kme::analysis
