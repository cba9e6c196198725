#pragma once
// The one-process wiring: the ODE plant and the walking controller in one loop (no DDS), used
// by pivot_sim, the Poincare analysis and the walking tests. Same libraries as the services.
#include <functional>
#include <optional>
#include <random>

#include "pivot/controller/walking_controller.hpp"
#include "pivot/estimator/state_estimator.hpp"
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
};

// Perturbation of a post-impact state for robustness tests: joint velocities scaled by up to
// +-velocity_fraction, torso roll and pitch changed by up to +-torso_angle with the swing leg's
// orientation kept (q4, q5 changed, q7, q6 compensating), so the pinned-foot state stays valid.
CanonicalState perturbed_state(const CanonicalState& s, std::mt19937& rng, double velocity_fraction = 0.1, double torso_angle = 0.03);

}  // namespace pivot
