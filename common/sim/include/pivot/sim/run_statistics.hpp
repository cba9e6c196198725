#pragma once
// Figures of a walking run for summary.json: torques, contact forces, QP solve times, the
// step-to-step behaviour of the post-impact state.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "pivot/latency/quantiles.hpp"
#include "pivot/sim/walking_simulation.hpp"

#include <iosfwd>

namespace pivot {

struct StepRecord {
  unsigned index = 0;
  double t = 0;                                     // time of the impact that started the step [s]
  double xc = 0, yc = 0;                            // post-impact COM, stance frame [m]
  double lx = 0, ly = 0;                            // post-impact L/m [m^2/s]
  double period = 0;                                // duration of the previous step [s]
  double length = 0;                                // distance between the last two pivots [m]
  double max_abs_u = 0;                             // over the previous step [N m]
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();  // world
};

// How a run ended (from the plant in one process, or from GroundTruth over DDS).
struct RunOutcome {
  unsigned steps = 0;
  double sim_seconds = 0;
  bool fallen = false;
  std::string fall_reason;
  std::uint64_t clamped_commands = 0;
  std::uint64_t coulomb_resolved_ticks = 0, coulomb_unresolved_ticks = 0;  // Plant::coulomb_counts
};
RunOutcome outcome_of(const Plant& plant);

class RunStatistics {
 public:
  RunStatistics(const GaitParameters& gait, double friction_coefficient);
  void add_tick(const TickRecord& r);  // includes the QP solve if r.control.solved
  void add_qp_solve(double solve_time_us, MpcStatus status, double slack, bool yaw_limit_dropped = false);
  void add_impact(const Plant& plant, const BipedModel& model);
  void add_impact(unsigned index, double t, const CanonicalState& s, const Eigen::Vector3d& pivot, const BipedModel& model);
  const std::vector<StepRecord>& steps() const { return steps_; }
  // summary.json's figures of the run (RunFolder writes them); wall_seconds for the real-time factor.
  nlohmann::ordered_json summary(const RunOutcome& run, double wall_seconds) const;
  double qp_percentile_ms(double p) const;
  double max_abs_torque() const { return max_u_; }
  double min_normal_force() const { return min_fn_; }
  double max_friction_ratio() const { return max_ratio_; }
  double step_period_cv(std::size_t last) const;
  double postimpact_xc_err(std::size_t last) const;
  double postimpact_ly_err_rel(std::size_t last) const;
  double qp_slack_max() const { return slack_max_; }
  // The feet (TickRecord::feet): how far the feet slid while in contact, how long the stance
  // foot was off the ground and both were, and the largest moment about the vertical the
  // stance foot's ground held per newton of normal force (the patch a foot needs: a pin's
  // moment or a patch's torsional friction), outside impact ticks and above 50 N.
  double slip_distance() const { return slip_m_; }
  double stance_off_ground_seconds() const { return stance_off_s_; }
  double airborne_seconds() const { return airborne_s_; }
  double max_yaw_moment_ratio() const { return max_yaw_ratio_; }
  // The contact model the figures come from ("pinned", "frictional"), for summary.json.
  void set_contact(const std::string& model) { contact_ = model; }
  double mean_speed() const;
  // Mechanical cost of transport: the joints' absolute work, sum_i integral |u_i qd_i| dt over
  // the actuated joints, per weight and horizontal distance of the COM. NaN until the robot's
  // mass is set (set_robot) or before the COM has moved.
  void set_robot(double mass_kg, double gravity) { mass_kg_ = mass_kg, gravity_ = gravity; }
  double joint_work() const { return work_j_; }
  double cost_of_transport() const;

 private:
  GaitParameters gait_;
  double mu_;
  std::vector<StepRecord> steps_;
  StreamingQuantiles qp_ms_{1e-4, 1e4};  // QP solve times [ms], constant memory
  double max_u_ = 0, min_fn_ = 1e300, max_ratio_ = 0, slack_max_ = 0, step_max_u_ = 0;
  unsigned tick_step_ = 0;  // step index of the previous tick (impact ticks: index changed)
  bool have_tick_step_ = false;
  std::size_t bounded_solves_ = 0, fallbacks_ = 0, yaw_limit_dropped_ = 0, ticks_ = 0;
  Eigen::Vector3d com_start_ = Eigen::Vector3d::Zero(), com_end_ = Eigen::Vector3d::Zero();
  double t_start_ = 0, t_end_ = 0;
  bool have_start_ = false;
  double work_j_ = 0, mass_kg_ = 0, gravity_ = 9.81;
  double slip_m_ = 0, stance_off_s_ = 0, airborne_s_ = 0, max_yaw_ratio_ = 0, last_t_ = 0;
  std::string contact_ = "pinned";
};

// recording.csv: one row per tick (pivot sim, pivot walk; read by pivot plot).
void write_recording_header(std::ostream& f);
void write_recording_row(std::ostream& f, const TickRecord& r);
// Stick-figure points of a state (world), as in TickRecord::figure.
std::array<Eigen::Vector3d, kFigurePoints> figure_points(const BipedModel& model, const StanceFrame& f, const Eigen::VectorXd& q);

}  // namespace pivot
