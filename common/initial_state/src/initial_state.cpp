#include "pivot/initial_state/initial_state.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <unsupported/Eigen/AutoDiff>

#include <sstream>
#include <stdexcept>

namespace pivot {
namespace {

using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;
constexpr int kNumConstraints = 7;     // r_c (3), theta_x, theta_y, z_s, y_s
constexpr double kSwingXWeight = 100;  // soft target on x_s relative to staying near the guess

// Constraint function g(q) - target, templated for AutoDiff.
template <class S>
Eigen::Matrix<S, kNumConstraints, 1> residual(const BipedModel& model, const PostImpactTargets& t, const VecX<S>& q) {
  Eigen::Matrix<S, kNumConstraints, 1> g;
  const Vec3<S> c = model.com<S>(q);
  const Vec3<S> s = model.swing_foot<S>(q);
  g << c(0) - t.com(0), c(1) - t.com(1), c(2) - t.com(2), BipedModel::theta_x<S>(q), BipedModel::theta_y<S>(q), s(2) - t.swing_foot(2),
      s(1) - t.swing_foot(1);
  return g;
}

class PostImpactNlp : public Ipopt::TNLP {
 public:
  PostImpactNlp(const BipedModel& model, const PostImpactTargets& t) : model_(model), t_(t) {}
  Eigen::VectorXd solution = Eigen::VectorXd::Zero(kNumQ);

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h, IndexStyleEnum& style) override {
    n = kNumQ;
    m = kNumConstraints;
    nnz_jac = kNumQ * kNumConstraints;
    nnz_h = 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m, Ipopt::Number* gl,
                       Ipopt::Number* gu) override {
    for (int i = 0; i < n; ++i) {
      xl[i] = -1.5;
      xu[i] = 1.5;
    }
    for (int i = 0; i < m; ++i) gl[i] = gu[i] = 0;
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool, Ipopt::Number* x, bool, Ipopt::Number*, Ipopt::Number*, Ipopt::Index, bool,
                          Ipopt::Number*) override {
    for (int i = 0; i < n; ++i) x[i] = t_.guess(i);
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(x, kNumQ);
    const double ex = model_.swing_foot<double>(q)(0) - t_.swing_foot(0);
    f = (q - t_.guess).squaredNorm() + kSwingXWeight * ex * ex;
    return true;
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* grad) override {
    VecX<AD> q(kNumQ);
    for (int i = 0; i < kNumQ; ++i) q(i) = AD(x[i], kNumQ, i);
    const AD ex = model_.swing_foot<AD>(q)(0) - AD(t_.swing_foot(0));
    AD f = AD(kSwingXWeight) * ex * ex;
    for (int i = 0; i < kNumQ; ++i) f += (q(i) - AD(t_.guess(i))) * (q(i) - AD(t_.guess(i)));
    for (int i = 0; i < kNumQ; ++i) grad[i] = f.derivatives()(i);
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) override {
    const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(x, kNumQ);
    const auto r = residual<double>(model_, t_, q);
    for (int i = 0; i < kNumConstraints; ++i) g[i] = r(i);
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index, Ipopt::Index* rows, Ipopt::Index* cols,
                  Ipopt::Number* values) override {
    if (!values) {
      for (int i = 0, k = 0; i < kNumConstraints; ++i)
        for (int j = 0; j < kNumQ; ++j, ++k) {
          rows[k] = i;
          cols[k] = j;
        }
      return true;
    }
    VecX<AD> q(kNumQ);
    for (int i = 0; i < kNumQ; ++i) q(i) = AD(x[i], kNumQ, i);
    const auto r = residual<AD>(model_, t_, q);
    for (int i = 0, k = 0; i < kNumConstraints; ++i)
      for (int j = 0; j < kNumQ; ++j, ++k) values[k] = r(i).derivatives()(j);
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number*, const Ipopt::Number*,
                         Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    for (int i = 0; i < n; ++i) solution(i) = x[i];
  }

 private:
  const BipedModel& model_;
  const PostImpactTargets& t_;
};

}  // namespace

InitialStateSolution solve_post_impact_state(const BipedModel& model, const PostImpactTargets& t) {
  if (t.guess.size() != kNumQ) throw std::runtime_error("initial state guess must have 8 entries");
  Ipopt::SmartPtr<PostImpactNlp> nlp = new PostImpactNlp(model, t);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetNumericValue("tol", 1e-12);
  app->Options()->SetNumericValue("constr_viol_tol", 1e-12);
  app->Options()->SetIntegerValue("max_iter", 500);
  if (app->Initialize() != Ipopt::Solve_Succeeded) throw std::runtime_error("Ipopt failed to initialise");
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);

  InitialStateSolution out;
  out.ipopt_status = static_cast<int>(status);
  const Eigen::VectorXd q = nlp->solution;
  out.constraint_violation = residual<double>(model, t, q).cwiseAbs().maxCoeff();
  if ((status != Ipopt::Solve_Succeeded && status != Ipopt::Solved_To_Acceptable_Level) || out.constraint_violation > 1e-8) {
    std::ostringstream os;
    os << "no joint configuration realises the post-impact targets (Ipopt status " << status << ", constraint violation "
       << out.constraint_violation << ")";
    throw std::runtime_error(os.str());
  }
  // Velocities: all targets are linear in qd; build A column by column.
  const double m = model.total_mass();
  Eigen::Matrix<double, kNumQ, kNumQ> A;
  for (int j = 0; j < kNumQ; ++j) {
    const Eigen::VectorXd e = Eigen::VectorXd::Unit(kNumQ, j);
    const Eigen::Vector3d L = model.angular_momentum<double>(q, e) / m;
    const Eigen::Vector3d vc = model.com_velocity<double>(q, e);
    const Eigen::Vector3d vs = model.swing_foot_velocity<double>(q, e);
    A.col(j) << L(0), L(1), BipedModel::theta_x<double>(e), BipedModel::theta_y<double>(e), vc(2), vs(0), vs(1), vs(2);
  }
  Eigen::Matrix<double, kNumQ, 1> b;
  b << t.momentum_per_mass(0), t.momentum_per_mass(1), 0, 0, t.com_vertical_velocity, t.swing_foot_velocity(0), t.swing_foot_velocity(1),
      t.swing_foot_velocity(2);
  const Eigen::FullPivLU<Eigen::Matrix<double, kNumQ, kNumQ>> lu(A);
  if (!lu.isInvertible()) throw std::runtime_error("post-impact velocity targets are not independent at this configuration");
  const Eigen::VectorXd qd = lu.solve(b);
  out.velocity_residual = (A * qd - b).norm();
  out.state.q = q;
  out.state.qd = qd;
  return out;
}

}  // namespace pivot
