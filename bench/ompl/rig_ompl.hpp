#pragma once
/// @file rig_ompl.hpp
/// The general 2-trailer planning problem posed for OMPL's control-based planners (benchmark peer only;
/// nothing in runtime/ links OMPL):
///   state   (x3, y3, theta3, beta3, beta2): SE2 (trailer rear axle, m, world frame; trailer heading, rad)
///           x R^2 (beta3, beta2 in [-beta_max, beta_max], rad, from the library's vehicle limits, pi/2
///           for the paper rig); x3, y3 bounded by the map.
///   control (alpha, d): steering angle alpha in [-alphaBound, alphaBound] (0.8 alpha_max, the bound the
///           library's primitives respect) and d in [-1, 1] whose sign selects v = +1 (forward) or -1.
///           Piecewise constant over a control duration: OMPL jumps alpha between segments, i.e. there is
///           no steering-rate limit (the lattice primitives obey |omega| <= omega_max, |u| <= u_max), so
///           OMPL solves an easier kinematic problem.
///   model   eq. (1), model::poseRate, integrated with classic RK4 in sub-steps of at most
///           kRk4MaxStepM metres of truck travel (time is the truck's travelled distance, |v| = 1).
///   valid   inside the state bounds and the rig's footprint free (footprint_raster.hpp), tested at
///           every propagation step (propagation_step_m of truck travel); controls held for
///           min_control_steps ... max_control_steps propagation steps.
///   goal    within 0.5 m of the goal position and 0.1 rad of every goal angle (theta3 wrapped, beta3,
///           beta2); sampleable (uniform in that box) so that RRT and SST can bias towards it.

#include <memory>
#include <string>

#include <ompl/base/State.h>
#include <ompl/control/SimpleSetup.h>

#include "g2t/model/vehicle.hpp"
#include "g2t/runtime/occupancy_grid.hpp"

namespace g2t::bench {

/// One configuration of the rig, m and rad, world frame.
struct RigPose {
  double x3 = 0.0, y3 = 0.0, theta3 = 0.0, beta3 = 0.0, beta2 = 0.0;
};

struct GoalTolerance {
  double position_m = 0.5;
  double angle_rad = 0.1;
};

/// The OMPL-side choices of the peer benchmark; bench/ompl/README.md gives the reasons at length.
struct RigOmplOptions {
  /// Validity (and, for RRT with intermediate states, the goal) is tested every this many m of truck
  /// travel: below the maps' 0.25 m cell and the 0.5 m goal radius, so no one-cell obstacle is stepped
  /// over and RRT cannot step over the goal box in position.
  double propagation_step_m = 0.2;
  /// A control is held for 5 ... 50 steps, i.e. 1 ... 10 m of truck travel. 1 m: at full steering the
  /// truck turns by tan(0.8 alpha_max) / L1 x 1 m ~ 0.16 rad, about the 0.1 rad goal tolerance, and the
  /// joint angles by less; shorter segments only make the tree denser. 10 m ~ L2 + L3 (the distance over
  /// which the joint angles settle to a new steering equilibrium) and the length scale of the lattice's
  /// own primitives, so the 20 m rig crosses the 100-200 m paper maps in tens of segments, not hundreds.
  unsigned min_control_steps = 5;
  unsigned max_control_steps = 50;
  /// RRT and SST: probability of steering towards a sample of the goal box instead of a uniform state.
  /// KPIECE1: probability of expanding from one of the motions closest to the goal found so far (its
  /// max_close_samples) instead of a cell chosen by score; it never samples the goal. 0.05 for all
  /// three: OMPL's default and its documented recommendation.
  double goal_bias = 0.05;
  /// Distance weights: the SE2 heading term and the (beta3, beta2) term are scaled so that 1 rad counts
  /// like this many metres (OMPL's SE2 default is 0.5 m per rad, too little for a 20 m rig).
  double heading_weight_m_per_rad = 5.0;
  double joint_weight_m_per_rad = 5.0;
  GoalTolerance goal;
};

constexpr double kRk4MaxStepM = 0.1;

/// The grid and the vehicle must outlive the returned setup. Throws std::invalid_argument for a start
/// whose footprint is in collision or outside the bounds.
std::unique_ptr<ompl::control::SimpleSetup> makeRigSetup(const runtime::OccupancyGrid& grid,
                                                         const model::VehicleParams& vehicle, const RigPose& start,
                                                         const RigPose& goal, const RigOmplOptions& options = {});

/// A fresh planner by name: "SST", "KPIECE1" or "RRT" (std::invalid_argument otherwise), OMPL's own
/// class with options.goal_bias set explicitly; RRT also adds the intermediate states of each motion to
/// its tree and tests them against the goal.
ompl::base::PlannerPtr makePlanner(const std::string& name, const ompl::control::SpaceInformationPtr& si,
                                   const RigOmplOptions& options = {});

/// One line naming every parameter the planner declares (Planner::params()) with its current value,
/// e.g. "goal_bias 0.05, pruning_radius 0.5, selection_radius 1.5", so the report says what was run.
std::string plannerSettings(const ompl::base::Planner& planner);

/// Reads a state of the space made by makeRigSetup.
RigPose rigPose(const ompl::base::State* s);

}  // namespace g2t::bench
