#pragma once
// The one-process wiring: the ODE plant and the walking controller in one loop (no DDS), used
// by pivot_sim, the Poincare analysis and the walking tests. Same libraries as the services.
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <random>

#include "pivot/controller/impact_anticipation.hpp"
#include "pivot/controller/walking_controller.hpp"
#include "pivot/estimator/state_estimator.hpp"
#include "pivot/plant/command_arbiter.hpp"
#include "pivot/plant/plant.hpp"

namespace pivot {

// World points of the stick figure, for animations: stance foot, stance knee, stance hip,
// swing hip, swing knee, swing foot, torso top, COM.
constexpr int kFigurePoints = 8;

struct TickRecord {
  double t = 0;
  unsigned step = 0;
  Leg stance = Leg::Right;
  CanonicalState state;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  // r_c, stance frame
  Eigen::Vector3d com_vel = Eigen::Vector3d::Zero();
  Eigen::Vector3d L = Eigen::Vector3d::Zero();            // about the pivot, stance frame
  Eigen::Vector3d pivot_force = Eigen::Vector3d::Zero();  // stance frame
  std::array<FootContact, 2> feet;                        // [0] right, [1] left, world (the last step's)
  JointVector u = JointVector::Zero();                    // u1..u6 (q3..q8)
  ControlStep control;
  std::array<Eigen::Vector3d, kFigurePoints> figure;
};

// An added sensor->command delay: the loop latency of the distributed stack, in one process.
// Each tick's answer (to the state of that tick) reaches the plant `ticks` ticks later, and the
// plant does with it what the plant service does (pivot::CommandArbiter, plant.yaml): the newest
// answer drives the joints; one for the previous stance never does (the joints swapped roles at
// the impact): the answer anticipated for the impact does, if the controller gave one
// (pivot::ImpactAnticipation, mpc.yaml's impact_anticipation_s), else the plant damps; none for
// longer than the command timeout: it damps. Before the first answer arrives the plant holds
// its state, as the service does.
struct CommandDelay {
  int ticks = 0;              // 0: the answer drives its own tick (no arbiter, the exact loop)
  ArbiterConfig arbiter;      // plant.yaml's command_timeout_s, damping_gain, impact_anticipation
  double anticipation_s = 0;  // the controller's impact anticipation horizon (0: none)
};

class WalkingSimulation {
 public:
  WalkingSimulation(const BipedModel& model, const PlantConfig& plant, const ControllerConfig& controller,
                    PlantEngine engine = PlantEngine::Ode);
  // Model error: the plant simulates plant_model (its masses, lengths) while the controller and
  // the estimator keep `model` (robot.yaml). Both models must outlive the simulation. The tick
  // records' COM, momentum and figure are the plant's truth (plant_model).
  WalkingSimulation(const BipedModel& model, const BipedModel& plant_model, const PlantConfig& plant, const ControllerConfig& controller,
                    PlantEngine engine = PlantEngine::Ode);
  void reset(Leg stance, const CanonicalState& s);
  // Feed the controller from the estimator on the plant's sensors instead of its exact state
  // (the wiring of the distributed stack, in one process).
  void use_estimator(const EstimatorConfig& config);
  // Answers reach the plant `delay.ticks` ticks after their sample (CommandDelay); throws
  // std::invalid_argument for a negative delay or a bad arbiter config. Kept across reset().
  void set_command_delay(const CommandDelay& delay);
  // With a delay: what the plant's arbiter did (damping ticks, anticipated impacts, refusals).
  const ArbiterCounters* command_counters() const { return arbiter_ ? &arbiter_->counters() : nullptr; }
  // One 1 ms tick: controller on the plant's exact state, then one physics step.
  StepEvents tick();
  // Ticks until the next impact; the post-impact state, or nothing on a fall or timeout.
  std::optional<CanonicalState> run_to_impact(double max_seconds = 2.0);
  const Plant& plant() const { return *plant_; }
  Plant& plant() { return *plant_; }
  WalkingController& controller() { return *controller_; }
  const TickRecord& last() const { return last_; }
  // Called after every tick with its record (recording, statistics).
  std::function<void(const TickRecord&)> on_tick;

 private:
  const BipedModel& model_;        // the controller's and the estimator's
  const BipedModel& plant_model_;  // the plant's (the same unless there is model error)
  ControllerConfig controller_config_;
  std::unique_ptr<Plant> plant_;
  std::unique_ptr<WalkingController> controller_;
  std::optional<EstimatorConfig> estimator_config_;
  std::unique_ptr<StateEstimator> estimator_;
  TickRecord last_;
  // The delayed loop (set_command_delay)
  std::optional<CommandDelay> delay_;
  std::optional<CommandArbiter> arbiter_;
  std::unique_ptr<ImpactAnticipation> anticipation_;
  std::deque<JointCommandSample> in_flight_;  // answers not yet at the plant, oldest first
  std::uint64_t seq_ = 0, stance_first_seq_ = 0;
  void reset_delay();
  StepEvents delayed_step(TickRecord& r, const CanonicalState& used, unsigned step, Leg stance);
};

// Perturbation of a post-impact state for robustness tests: joint velocities scaled by up to
// +-velocity_fraction, torso roll and pitch changed by up to +-torso_angle with the swing leg's
// orientation kept (q4, q5 changed, q7, q6 compensating), so the pinned-foot state stays valid.
CanonicalState perturbed_state(const CanonicalState& s, std::mt19937& rng, double velocity_fraction = 0.1, double torso_angle = 0.03);

}  // namespace pivot
