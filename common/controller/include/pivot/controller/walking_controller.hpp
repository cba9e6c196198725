#pragma once
// The mechanics-based walking controller (Sec. IV): gait planner -> outputs [PA eq. 19] ->
// MPC [PA eq. 32] [PA eq. 33] -> feedback linearization [PA eq. 31]. One implementation, wired either in one process
// (pivot_sim, Poincare analysis) or across the planner and MPC services.
#include "pivot/controller/gait_planner.hpp"
#include "pivot/controller/mpc.hpp"
#include "pivot/controller/outputs.hpp"

#include <limits>
#include <memory>

namespace pivot {

struct ControllerConfig {
  GaitParameters gait;
  MpcConfig mpc;
  int qp_period_ticks = 5;             // QP every 5 ticks of 1 ms: 200 Hz; the torque law runs every tick
  bool async_qp = false;               // real time: closed form at once, Ipopt in a worker thread
  bool exact_lie_derivatives = false;  // differentiate through the planner's k(q, qd) (outputs.hpp)
  bool contact_constraints = true;     // unilateral contact and friction in the QP
  double fz_min = 50;                  // minimum normal force the QP keeps [N]
  double friction = 0.6;               // friction coefficient the QP uses (below the plant's 0.7)
  double torsional_friction = 0;       // |yaw moment| <= this x f_z in the QP [m]; 0: off (the pin holds any)
  double tick_s = 0.001;
  void validate() const;
};

struct ControlStep {
  Eigen::Matrix<double, kNumActuated, 1> u = Eigen::Matrix<double, kNumActuated, 1>::Zero();  // u1..u6 (q3..q8)
  GaitPlan plan;
  OutputDynamics outputs;
  MpcSolution mpc;                         // the latest QP solution
  OutputVector mu = OutputVector::Zero();  // mu applied this tick
  bool solved = false;                     // a QP was solved this tick
  bool clamped = false;                    // u was clamped to u_max
};

// The planner's half: latches the step start at every impact and plans every tick.
// The plan of one sample: [PA eq. 24] .. [PA eq. 30], [PA eq. 34] from the step's start and the
// state (what GaitPlannerStage::update returns once the start is latched; the MPC evaluates it
// itself with reference_pairing: step_start).
// `time` is the sample's [s], on the clock of start.t_start.
GaitPlan plan_of_sample(const BipedModel& model, const GaitParameters& gait, const StepStart& start, double time, const Eigen::VectorXd& q,
                        const Eigen::VectorXd& qd);

class GaitPlannerStage {
 public:
  GaitPlannerStage(const BipedModel& model, const GaitParameters& gait) : model_(model), gait_(gait) { validate_for_robot(gait_); }
  GaitPlan update(double time, unsigned step_index, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
  const StepStart& step_start() const { return start_; }
  const GaitParameters& gait() const { return gait_; }
  void set_gait(const GaitParameters& g) {
    validate_for_robot(g);
    gait_ = g;
  }

 private:
  // The ranges, and a torque bound no higher than the robot's own limit.
  void validate_for_robot(const GaitParameters& g) const {
    g.validate();
    g.validate_orbit(model_.params().gravity);
    if (g.u_max > model_.params().torque_limit)
      throw std::invalid_argument("gait parameter 'u_max' out of range: " + std::to_string(g.u_max) +
                                  " N m is above the robot's limit of " + std::to_string(model_.params().torque_limit) + " N m");
  }
  const BipedModel& model_;
  GaitParameters gait_;
  StepStart start_;
  bool started_ = false;
  unsigned step_index_ = 0;
};

// The MPC's half: outputs and Lie derivatives for a plan, the QP on its schedule (at the first
// tick of each step, then on the samples qp_period_ticks apart counted from the step's first
// sample by their time, not by how many this stage took: two lanes, one of which missed a
// sample, still solve on the same samples), feedback linearization every tick.
class MpcStage {
 public:
  MpcStage(const BipedModel& model, const ControllerConfig& config);
  ~MpcStage();
  // `step_t_start`: the time of the step's first sample as the plan has it (the QP's schedule
  // counts from it); NaN: the first sample this stage took in the step.
  ControlStep update(double time, unsigned step_index, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const GaitPlan& plan,
                     const StepStart& start, double step_t_start = std::numeric_limits<double>::quiet_NaN());
  // The answer update() gives at the first tick of a step, with the QP solved at once (not by
  // the asynchronous worker); this stage's step, schedule and last solution are left as they were.
  ControlStep first_tick(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const GaitPlan& plan, const StepStart& start);
  // MPC problem of the current tick from the outputs and the plan.
  MpcProblem mpc_problem(const OutputDynamics& o, const GaitPlan& plan) const;
  const ControllerConfig& config() const { return config_; }

 private:
  OutputDynamics outputs_of(const GaitPlan& plan, const StepStart& start, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const;
  void apply_torque_law(ControlStep& out) const;  // u from mu [PA eq. 31], clamped to u_max

  const BipedModel& model_;
  ControllerConfig config_;
  MpcSolver mpc_;
  bool started_ = false;
  unsigned step_index_ = 0;
  double step_first_time_ = 0;  // the first sample this stage took in the step
  long next_qp_ = 0;            // the QP's next sample, counted from the step's first sample
  double solve_time_ = 0;
  MpcSolution last_;
  // Asynchronous Ipopt (async_qp): the newest problem that needs it, and its answer.
  struct Worker;
  std::unique_ptr<Worker> worker_;
};

// Both halves in one object (one process).
class WalkingController {
 public:
  WalkingController(const BipedModel& model, const ControllerConfig& config) : planner_(model, config.gait), mpc_(model, config) {}
  // (q, qd) in the stance frame; step_index increments at every impact.
  ControlStep update(double time, unsigned step_index, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    const GaitPlan plan = planner_.update(time, step_index, q, qd);
    ControlStep out = mpc_.update(time, step_index, q, qd, plan, planner_.step_start(), planner_.step_start().t_start);
    return out;
  }
  const StepStart& step_start() const { return planner_.step_start(); }
  const ControllerConfig& config() const { return mpc_.config(); }
  const GaitParameters& gait() const { return planner_.gait(); }  // in force
  static PlannerState planner_state(const BipedModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
  static StepStart step_start_of(const BipedModel& model, double time, const Eigen::VectorXd& q);

 private:
  GaitPlannerStage planner_;
  MpcStage mpc_;
};

}  // namespace pivot
