// kme/analysis/cmaes.hpp - a small ask/tell CMA-ES (Hansen's (mu/mu_w, lambda)-CMA-ES with rank-one
// and rank-mu covariance updates and cumulative step-size adaptation) on Eigen, for `kme refine`.
// It minimizes; the caller evaluates each generation's candidates however it likes (in parallel),
// then tells their values in the order asked. Box bounds are kept by mirroring a sample back into
// [lower, upper]. Everything random comes from one std::mt19937_64 seeded with `seed`: the same seed
// and the same told values give the same candidates, bit for bit.
//
//   kme::analysis::CmaesOptions o;  o.sigma = 0.3;  o.seed = 7;  o.lower = lo;  o.upper = hi;
//   kme::analysis::Cmaes es(x0, o);
//   while (es.evaluations() < budget) {
//     const auto& xs = es.ask();
//     std::vector<double> f(xs.size());  /* f[i] = objective(xs[i]) */
//     es.tell(f);
//   }
//   es.best_x(), es.best_f()
//
// Why not a library: docs/refine.md (Debian 12's pagmo 2.18 evaluates cmaes serially; libcmaes is
// not packaged).
#pragma once

#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Dense>

namespace kme::analysis {

struct CmaesOptions {
  int lambda = 0;            // population; 0 = 4 + floor(3 ln n)
  double sigma = 0.3;        // initial step size, in the units of x
  std::uint64_t seed = 1;
  Eigen::VectorXd lower, upper;  // bounds per coordinate; empty = unbounded
};

// the population CMA-ES uses by default for n variables: 4 + floor(3 ln n)
int cmaes_default_lambda(int n);

class Cmaes {
 public:
  Cmaes(const Eigen::VectorXd& x0, const CmaesOptions& options);

  // this generation's candidates (lambda of them, within the bounds); asking again before tell()
  // gives the same ones
  const std::vector<Eigen::VectorXd>& ask();
  // their objective values, in the order asked (lower is better); NaN counts as worst
  void tell(const std::vector<double>& values);

  int dimension() const { return n_; }
  int lambda() const { return lambda_; }
  int generation() const { return generation_; }
  long evaluations() const { return evaluations_; }
  double sigma() const { return sigma_; }
  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::MatrixXd& covariance() const { return c_; }
  // the best candidate told so far (x0 and +infinity before the first tell)
  const Eigen::VectorXd& best_x() const { return best_x_; }
  double best_f() const { return best_f_; }

 private:
  void set_parameters();
  void decompose();
  Eigen::VectorXd into_bounds(Eigen::VectorXd x) const;

  int n_ = 0, lambda_ = 0, mu_ = 0, generation_ = 0;
  long evaluations_ = 0;
  bool asked_ = false;
  Eigen::VectorXd weights_, lower_, upper_;
  double mueff_ = 0, cc_ = 0, cs_ = 0, c1_ = 0, cmu_ = 0, damps_ = 0, chi_n_ = 0;
  Eigen::VectorXd mean_, pc_, ps_, d_;
  Eigen::MatrixXd c_, b_, inv_sqrt_c_;
  double sigma_ = 0;
  std::vector<Eigen::VectorXd> candidates_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::VectorXd best_x_;
  double best_f_ = std::numeric_limits<double>::infinity();
};

}  // namespace kme::analysis
