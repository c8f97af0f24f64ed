// The OMPL formulation of the general 2-trailer problem for the peer benchmark; see rig_ompl.hpp.
#include "rig_ompl.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/control/planners/kpiece/KPIECE1.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/util/RandomNumbers.h>

#include "footprint_raster.hpp"
#include "g2t/model/kinematics.hpp"

namespace ob = ompl::base;
namespace oc = ompl::control;

namespace g2t::bench {
namespace {

/// a wrapped into [-pi, pi), the range OMPL's SO2StateSpace accepts (pi itself is out of bounds).
double wrapPi(double a) {
  const double w = std::remainder(a, 2.0 * M_PI);
  return w >= M_PI ? w - 2.0 * M_PI : w;
}

void setRigPose(ob::State* s, const RigPose& p) {
  auto* c = s->as<ob::CompoundState>();
  auto* se2 = c->as<ob::SE2StateSpace::StateType>(0);
  se2->setXY(p.x3, p.y3);
  se2->setYaw(wrapPi(p.theta3));
  double* b = c->as<ob::RealVectorStateSpace::StateType>(1)->values;
  b[0] = p.beta3;
  b[1] = p.beta2;
}

model::Pose<double> toPose(const RigPose& r) {
  model::Pose<double> p;
  p << r.x3, r.y3, r.theta3, r.beta3, r.beta2;
  return p;
}

/// KPIECE1's grid: (x3, y3, theta3), cells of 2.5 m x 2.5 m x 30 degrees.
class RigProjection : public ob::ProjectionEvaluator {
 public:
  explicit RigProjection(const ob::StateSpace* space) : ob::ProjectionEvaluator(space) {}
  unsigned int getDimension() const override { return 3; }
  void defaultCellSizes() override { cellSizes_ = {2.5, 2.5, M_PI / 6.0}; }
  void project(const ob::State* state, Eigen::Ref<Eigen::VectorXd> projection) const override {
    const RigPose p = rigPose(state);
    projection(0) = p.x3;
    projection(1) = p.y3;
    projection(2) = p.theta3;
  }
};

/// Eq. (1) with alpha = control[0] and v = sign(control[1]), RK4 over `duration` m of truck travel.
class RigPropagator : public oc::StatePropagator {
 public:
  RigPropagator(const oc::SpaceInformationPtr& si, const model::Geometry& g) : oc::StatePropagator(si), g_(g) {}

  void propagate(const ob::State* state, const oc::Control* control, double duration,
                 ob::State* result) const override {
    const double* u = control->as<oc::RealVectorControlSpace::ControlType>()->values;
    const double alpha = u[0];
    const double v = u[1] >= 0.0 ? 1.0 : -1.0;
    const int n = std::max(1, static_cast<int>(std::ceil(duration / kRk4MaxStepM - 1e-9)));
    const double h = duration / n;
    model::Pose<double> p = toPose(rigPose(state));
    for (int i = 0; i < n; ++i) {
      const model::Pose<double> k1 = model::poseRate<double>(g_, p, alpha, v);
      const model::Pose<double> k2 = model::poseRate<double>(g_, p + 0.5 * h * k1, alpha, v);
      const model::Pose<double> k3 = model::poseRate<double>(g_, p + 0.5 * h * k2, alpha, v);
      const model::Pose<double> k4 = model::poseRate<double>(g_, p + h * k3, alpha, v);
      p += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    setRigPose(result, {p(model::kX3), p(model::kY3), p(model::kTheta3), p(model::kBeta3), p(model::kBeta2)});
  }

 private:
  model::Geometry g_;
};

class RigValidityChecker : public ob::StateValidityChecker {
 public:
  RigValidityChecker(const ob::SpaceInformationPtr& si, const runtime::OccupancyGrid& grid,
                     const model::VehicleParams& vehicle)
      : ob::StateValidityChecker(si), grid_(grid), vehicle_(vehicle) {}
  bool isValid(const ob::State* s) const override {
    return si_->satisfiesBounds(s) && rigFree(grid_, vehicle_, toPose(rigPose(s)));
  }

 private:
  const runtime::OccupancyGrid& grid_;
  const model::VehicleParams& vehicle_;
};

/// The brief's goal box; distance for biasing and approximate solutions: position error (m) plus the
/// weighted angle errors (same weights as the state-space metric).
class RigGoal : public ob::GoalSampleableRegion {
 public:
  RigGoal(const ob::SpaceInformationPtr& si, const RigPose& goal, const RigOmplOptions& o)
      : ob::GoalSampleableRegion(si), goal_(goal), o_(o) {
    setThreshold(o.goal.position_m);
  }

  bool isSatisfied(const ob::State* st) const override {
    const RigPose p = rigPose(st);
    return std::hypot(p.x3 - goal_.x3, p.y3 - goal_.y3) <= o_.goal.position_m &&
           std::abs(wrapPi(p.theta3 - goal_.theta3)) <= o_.goal.angle_rad &&
           std::abs(p.beta3 - goal_.beta3) <= o_.goal.angle_rad && std::abs(p.beta2 - goal_.beta2) <= o_.goal.angle_rad;
  }
  bool isSatisfied(const ob::State* st, double* distance) const override {
    if (distance) *distance = distanceGoal(st);
    return isSatisfied(st);
  }
  double distanceGoal(const ob::State* st) const override {
    const RigPose p = rigPose(st);
    return std::hypot(p.x3 - goal_.x3, p.y3 - goal_.y3) +
           o_.heading_weight_m_per_rad * std::abs(wrapPi(p.theta3 - goal_.theta3)) +
           o_.joint_weight_m_per_rad * (std::abs(p.beta3 - goal_.beta3) + std::abs(p.beta2 - goal_.beta2));
  }
  void sampleGoal(ob::State* st) const override {
    const double r = 0.999 * o_.goal.position_m * std::sqrt(rng_.uniform01());
    const double phi = rng_.uniformReal(-M_PI, M_PI);
    const double a = 0.999 * o_.goal.angle_rad;
    setRigPose(st, {goal_.x3 + r * std::cos(phi), goal_.y3 + r * std::sin(phi),
                    goal_.theta3 + rng_.uniformReal(-a, a), goal_.beta3 + rng_.uniformReal(-a, a),
                    goal_.beta2 + rng_.uniformReal(-a, a)});
  }
  unsigned int maxSampleCount() const override { return std::numeric_limits<unsigned int>::max(); }

 private:
  RigPose goal_;
  RigOmplOptions o_;
  mutable ompl::RNG rng_;
};

}  // namespace

RigPose rigPose(const ob::State* s) {
  const auto* c = s->as<ob::CompoundState>();
  const auto* se2 = c->as<ob::SE2StateSpace::StateType>(0);
  const double* b = c->as<ob::RealVectorStateSpace::StateType>(1)->values;
  return {se2->getX(), se2->getY(), se2->getYaw(), b[0], b[1]};
}

std::unique_ptr<oc::SimpleSetup> makeRigSetup(const runtime::OccupancyGrid& grid, const model::VehicleParams& vehicle,
                                              const RigPose& start, const RigPose& goal, const RigOmplOptions& o) {
  auto se2 = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds xy(2);
  xy.setLow(0, grid.originX());
  xy.setHigh(0, grid.originX() + grid.width() * grid.resolution());
  xy.setLow(1, grid.originY());
  xy.setHigh(1, grid.originY() + grid.height() * grid.resolution());
  se2->setBounds(xy);
  se2->setSubspaceWeight(1, o.heading_weight_m_per_rad);
  auto joints = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds jb(2);
  jb.setLow(0, -vehicle.limits.beta3_max);
  jb.setHigh(0, vehicle.limits.beta3_max);
  jb.setLow(1, -vehicle.limits.beta2_max);
  jb.setHigh(1, vehicle.limits.beta2_max);
  joints->setBounds(jb);
  auto space = std::make_shared<ob::CompoundStateSpace>();
  space->addSubspace(se2, 1.0);
  space->addSubspace(joints, o.joint_weight_m_per_rad);
  space->registerDefaultProjection(std::make_shared<RigProjection>(space.get()));

  auto controls = std::make_shared<oc::RealVectorControlSpace>(space, 2);
  ob::RealVectorBounds cb(2);
  cb.setLow(0, -vehicle.limits.alphaBound());
  cb.setHigh(0, vehicle.limits.alphaBound());
  cb.setLow(1, -1.0);
  cb.setHigh(1, 1.0);
  controls->setBounds(cb);

  auto ss = std::make_unique<oc::SimpleSetup>(controls);
  const oc::SpaceInformationPtr& si = ss->getSpaceInformation();
  si->setPropagationStepSize(o.propagation_step_m);
  si->setMinMaxControlDuration(o.min_control_steps, o.max_control_steps);
  ss->setStatePropagator(std::make_shared<RigPropagator>(si, vehicle.geometry));
  ss->setStateValidityChecker(std::make_shared<RigValidityChecker>(si, grid, vehicle));

  ob::ScopedState<> s(space);
  setRigPose(s.get(), start);
  ss->setStartState(s);
  ss->setGoal(std::make_shared<RigGoal>(si, goal, o));
  // Any solution is good enough: SST (asymptotically optimal) then stops at its first solution too, so
  // every planner's solve() time is its time to first solution.
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
  ss->setOptimizationObjective(objective);
  ss->setup();
  if (!si->satisfiesBounds(s.get())) {
    throw std::invalid_argument("OMPL peer: the start configuration is outside the state bounds");
  }
  if (!si->isValid(s.get())) throw std::invalid_argument("OMPL peer: the start footprint is in collision");
  return ss;
}

ob::PlannerPtr makePlanner(const std::string& name, const oc::SpaceInformationPtr& si, const RigOmplOptions& o) {
  if (name == "SST") {
    auto p = std::make_shared<oc::SST>(si);
    p->setGoalBias(o.goal_bias);
    // Radii in the state metric (m + weighted rad): OMPL's defaults (0.2 / 0.1) are tuned for unit-size
    // robots; these keep about one witness per rig-width cell.
    p->setSelectionRadius(1.5);
    p->setPruningRadius(0.5);
    return p;
  }
  if (name == "KPIECE1") {
    auto p = std::make_shared<oc::KPIECE1>(si);
    p->setGoalBias(o.goal_bias);  // here: expand from one of the motions closest to the goal
    return p;
  }
  if (name == "RRT") {
    auto p = std::make_shared<oc::RRT>(si);
    p->setGoalBias(o.goal_bias);
    // Every propagation step becomes a tree node and is tested against the goal; without it RRT only
    // tests the end of a 1 ... 10 m motion against the 0.5 m / 0.1 rad box. (KPIECE1 splits its motions
    // where the projection cell changes and tests each piece's end; SST tests motion ends.)
    p->setIntermediateStates(true);
    return p;
  }
  throw std::invalid_argument("unknown OMPL planner '" + name + "' (SST, KPIECE1, RRT)");
}

std::string plannerSettings(const ob::Planner& planner) {
  std::map<std::string, std::string> params;
  planner.params().getParams(params);
  std::string out;
  for (const auto& [key, value] : params) out += (out.empty() ? "" : ", ") + key + " " + value;
  return out;
}

}  // namespace g2t::bench
