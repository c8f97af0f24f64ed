#pragma once
/// @file yard_generator.hpp
/// Seeded generator of truck-yard planning problems (issue 15): an occupancy grid in the ROS map_server
/// layout and a start and goal pose of the rig, for a handful of yard classes (YardClass). Deterministic
/// across machines: the random numbers come from SplitMix64 (fully specified integer arithmetic) mapped
/// to ranges by our own code (no std:: distributions, whose output is implementation-defined), and the
/// geometry uses only IEEE double arithmetic (+ - * / and sqrt/floor), so one (class, seed) gives the
/// same map bytes and poses everywhere.
///
/// Frames and units: metres, world frame; map origin (0, 0), cell (ix, iy) covers
/// [ix res, (ix + 1) res) x [iy res, (iy + 1) res); row 0 of the grid is the lowest y (occupancy_grid.hpp).
/// Poses are the trailer's rear-axle position, heading theta3 and equilibrium steering alpha_e.
///
/// Start and goal are valid: the rig standing there is collision-free (CollisionChecker::stateFree on the
/// map). They are lattice states (YardOptions::off_lattice = false) - the planner's start until
/// off-lattice starts exist; with off_lattice they are perturbed inside the lattice cell (position within
/// half a cell, heading within half a heading step, steering between equilibria) and the snapped state
/// is the one checked. Not thread-safe (one generator per thread); the footprint table and primitive set
/// must outlive it.

#include <cstdint>
#include <string>
#include <vector>

#include "g2t/runtime/collision_checker.hpp"
#include "g2t/runtime/lattice_state.hpp"
#include "g2t/runtime/occupancy_grid.hpp"
#include "g2t/runtime/primitive_set.hpp"
#include "g2t/runtime/swept_footprint.hpp"

namespace g2t::yards {

enum class YardClass {
  kRect5,        ///< random axis-aligned rectangles (2-20 m sides) covering 5 % of the map's interior
  kRect10,       ///< ... 10 %
  kRect20,       ///< ... 20 %
  kTrailerYard,  ///< rows of parked trailers and a dock wall with loading bays; goal: reverse into a free bay
  kCorridor,     ///< a corridor with walls alternating from both sides that force lateral swings
  kGates,        ///< 1-3 walls across the map, each with one gate 4-6 m wide; start and goal on either side
  kUnreachable,  ///< goal inside a walled room whose opening (if any) is narrower than the trailer
};
/// The class's name in files and reports ("rect5", "rect10", "rect20", "trailer_yard", "corridor",
/// "gates", "unreachable").
const char* toString(YardClass c);
/// Parses a name of toString; throws std::invalid_argument naming the unknown name and the valid ones.
YardClass parseYardClass(const std::string& name);
/// Every class, in report order.
std::vector<YardClass> allYardClasses();

struct YardOptions {
  /// Map side, m (square map). 200 m: the yard size.
  double size_m = 200.0;
  /// Map cell, m; the lattice resolution must be an integer multiple (swept_footprint.hpp). 0.25 m: the
  /// paper maps' cell.
  double resolution_m = 0.25;
  /// Start and goal perturbed off the lattice (for off-lattice starts, issue 11); off: lattice states.
  bool off_lattice = false;
  /// Minimum start-goal distance, m, for the classes with free placement (rect*, gates).
  double min_separation_m = 50.0;
  /// Pose draws per pose before the generator gives up on a layout and draws a new one.
  int pose_attempts = 20000;
};

struct YardInstance {
  std::string name;  ///< "<class>_<seed>"
  YardClass cls = YardClass::kRect5;
  uint64_t seed = 0;
  runtime::OccupancyGrid grid;
  runtime::ContinuousState start, goal;
  double occupied_fraction = 0.0;  ///< of all map cells
  /// True for kUnreachable: the goal is unreachable by construction (proof in bench/yards/README.md).
  bool unreachable_by_construction = false;
};

class YardGenerator {
 public:
  /// `footprints` must be the set's table for maps of options.resolution_m with origin (0, 0)
  /// (std::invalid_argument otherwise, or for a non-positive size or resolution).
  YardGenerator(const runtime::PrimitiveSet& set, const runtime::SweptFootprints& footprints,
                const YardOptions& options = {});

  /// The instance of `cls` for `seed`. Throws std::runtime_error naming class and seed if no valid
  /// layout with valid poses was found within 50 layouts (does not happen for the default options).
  YardInstance make(YardClass cls, uint64_t seed) const;

 private:
  const runtime::PrimitiveSet* set_;
  const runtime::SweptFootprints* fp_;
  YardOptions opt_;
};

/// Writes NAME.yaml + NAME.pgm (ROS map_server, occupied 0 / free 254, negate 0, thresholds 0.65 / 0.196)
/// and NAME.scenario.yaml (configs/scenarios/README.md) into `dir` (created if missing), each through a
/// temporary file renamed into place. Returns the scenario file's path. Throws on I/O errors naming the
/// file.
std::string writeYard(const YardInstance& y, const std::string& dir);

/// The seed of instance `index` of a class whose base seed is `base` (SplitMix64 of base + index): the
/// benchmark's instance seeds.
uint64_t instanceSeed(uint64_t base, int index);

}  // namespace g2t::yards
