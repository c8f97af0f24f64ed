#pragma once
// Internal: Library::samples_on_demand for a library file (ReadOptions::samples_on_demand).
#include <memory>
#include <string>
#include <vector>

#include "g2t/schema/library.hpp"
#include "g2t/schema/validate.hpp"
#include "h5_reader.hpp"

namespace g2t::schema::detail {

/// The open trajectory datasets of a file and their row offsets (traj_offset), as readPrimitives found them.
struct TrajectoryRows {
  h5::Data t, states, u;
  std::vector<uint64_t> offset;  ///< [P + 1]
};

/// Takes over the open file and datasets; call with the HDF5 session held.
std::shared_ptr<const TrajectorySource> fileTrajectories(const h5::Reader& reader, h5::File file, TrajectoryRows rows,
                                                         const PlanningTolerances& tol);

}  // namespace g2t::schema::detail
