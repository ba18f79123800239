// The CMA-ES of cmaes.hpp on the classic test functions: it converges within a budget, the same
// seed gives the same run, and every candidate is within the bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "kme/analysis/cmaes.hpp"

namespace kme::analysis {
namespace {

using Objective = std::function<double(const Eigen::VectorXd&)>;

double sphere(const Eigen::VectorXd& x) { return x.squaredNorm(); }

double ellipsoid(const Eigen::VectorXd& x) {
  double f = 0;
  const auto n = static_cast<double>(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) f += std::pow(1e6, static_cast<double>(i) / (n - 1)) * x(i) * x(i);
  return f;
}

double rosenbrock(const Eigen::VectorXd& x) {
  double f = 0;
  for (Eigen::Index i = 0; i + 1 < x.size(); ++i)
    f += 100 * std::pow(x(i + 1) - x(i) * x(i), 2) + std::pow(1 - x(i), 2);
  return f;
}

CmaesOptions options(double sigma, std::uint64_t seed) {
  CmaesOptions o;
  o.sigma = sigma;
  o.seed = seed;
  return o;
}

// runs until f < target or the budget is spent; returns the evaluations used
long minimize(Cmaes& es, const Objective& f, long budget, double target) {
  while (es.evaluations() < budget && es.best_f() >= target) {
    const auto& xs = es.ask();
    std::vector<double> v;
    for (const auto& x : xs) v.push_back(f(x));
    es.tell(v);
  }
  return es.evaluations();
}

TEST(Cmaes, DefaultPopulation) {
  EXPECT_EQ(cmaes_default_lambda(11), 11);
  EXPECT_EQ(cmaes_default_lambda(26), 13);
  EXPECT_EQ(cmaes_default_lambda(100), 17);
  EXPECT_EQ(cmaes_default_lambda(260), 20);
}

TEST(Cmaes, SphereConverges) {
  Cmaes es(Eigen::VectorXd::Constant(10, 1.0), options(0.5, 3));
  EXPECT_EQ(es.lambda(), 10);
  const long used = minimize(es, sphere, 3000, 1e-10);
  EXPECT_LT(es.best_f(), 1e-10) << "after " << used;
  EXPECT_LT(used, 2500);
}

TEST(Cmaes, IllConditionedEllipsoidConverges) {
  // the covariance has to learn a 1:1000 scaling per axis
  Cmaes es(Eigen::VectorXd::Constant(8, 1.0), options(0.5, 5));
  minimize(es, ellipsoid, 12000, 1e-8);
  EXPECT_LT(es.best_f(), 1e-8);
}

TEST(Cmaes, RosenbrockConverges) {
  Cmaes es(Eigen::VectorXd::Zero(5), options(0.5, 11));
  minimize(es, rosenbrock, 15000, 1e-8);
  EXPECT_LT(es.best_f(), 1e-8);
  EXPECT_NEAR(es.best_x()(0), 1.0, 1e-3);
  EXPECT_NEAR(es.best_x()(4), 1.0, 1e-3);
}

TEST(Cmaes, SameSeedSameRun) {
  auto run = [](std::uint64_t seed) {
    Cmaes es(Eigen::VectorXd::Constant(6, 0.5), options(0.3, seed));
    minimize(es, rosenbrock, 600, -1);
    return es;
  };
  const Cmaes a = run(9), b = run(9), c = run(10);
  EXPECT_EQ(a.best_f(), b.best_f());  // bit for bit
  EXPECT_EQ(a.best_x(), b.best_x());
  EXPECT_EQ(a.mean(), b.mean());
  EXPECT_EQ(a.sigma(), b.sigma());
  EXPECT_NE(a.mean(), c.mean());
}

TEST(Cmaes, CandidatesStayWithinTheBounds) {
  // the sphere's minimum lies outside: the best is on the lower bound
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(4, 0.5), hi = Eigen::VectorXd::Constant(4, 2.0);
  CmaesOptions o = options(2.0, 2);
  o.lower = lo;
  o.upper = hi;
  Cmaes es(Eigen::VectorXd::Constant(4, 1.5), o);
  for (int g = 0; g < 150; ++g) {
    const auto& xs = es.ask();
    std::vector<double> v;
    for (const auto& x : xs) {
      for (Eigen::Index i = 0; i < x.size(); ++i) {
        ASSERT_GE(x(i), 0.5);
        ASSERT_LE(x(i), 2.0);
      }
      v.push_back(sphere(x));
    }
    es.tell(v);
  }
  for (Eigen::Index i = 0; i < 4; ++i) EXPECT_NEAR(es.best_x()(i), 0.5, 1e-3);
  EXPECT_NEAR(es.best_f(), 1.0, 1e-2);
}

TEST(Cmaes, NanIsWorst) {
  Cmaes es(Eigen::VectorXd::Constant(3, 1.0), options(0.3, 1));
  for (int g = 0; g < 60; ++g) {
    const auto& xs = es.ask();
    std::vector<double> v;
    for (const auto& x : xs) v.push_back(x(0) > 1.2 ? std::nan("") : sphere(x));
    es.tell(v);
  }
  EXPECT_TRUE(std::isfinite(es.best_f()));
  EXPECT_LT(es.best_f(), 1e-3);
}

}  // namespace
}  // namespace kme::analysis
