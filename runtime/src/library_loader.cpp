#include "g2t/runtime/library_loader.hpp"

#include <stdexcept>

#include "g2t/schema/library_io.hpp"

namespace g2t::runtime {

schema::Library loadLibrary(const std::string& path, const ValidationTolerances& tol, const LoadOptions& options) {
  schema::ReadOptions read;
  if (options.samples_on_demand) read.samples_on_demand = schema::PlanningTolerances{tol.position_m, tol.angle_rad, tol.cost_rel};
  read.heuristic_in_place = options.heuristic_in_place;
  schema::Library lib = schema::readLibrary(path, read);
  try {
    validateLibrary(lib, tol);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
  return lib;
}

}  // namespace g2t::runtime
