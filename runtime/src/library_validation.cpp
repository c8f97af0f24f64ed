#include "g2t/runtime/library_validation.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "g2t/schema/validate.hpp"

namespace g2t::runtime {

void validateLibrary(const schema::Library& lib, const ValidationTolerances& tol) {
  // The one rule set, shared with `lattice-factory inspect` (schema/validate.hpp).
  try {
    schema::validateForPlanning(lib, "", {tol.position_m, tol.angle_rad, tol.cost_rel});
  } catch (const schema::FormatError& e) {
    throw std::invalid_argument(std::string("library: ") + e.what());
  }
}

}  // namespace g2t::runtime
