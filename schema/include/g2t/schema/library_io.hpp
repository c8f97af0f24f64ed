#pragma once
/// @file library_io.hpp
/// Writing and reading a primitive library as one HDF5 file (layout: schema/README.md). This is the only
/// code that knows the file format. Both functions throw g2t::schema::FormatError on any failure and never
/// let HDF5 print to stderr. Thread safe: calls are serialised internally.
///
/// Units are those of library.hpp (metres, radians, "time" = metres of truck travel).

#include <cstddef>
#include <optional>
#include <string>

#include "g2t/schema/format_error.hpp"
#include "g2t/schema/library.hpp"
#include "g2t/schema/validate.hpp"

namespace g2t::schema {

/// What readLibrary() loads. Skipped parts are left empty in the returned Library; their shapes and the
/// indices into them are still checked. The runtime wants everything but the OCP records.
struct ReadOptions {
  bool load_trajectories = true;  ///< Primitive::t, states, u (the bulk of the file)
  bool load_ocps = true;          ///< Library::ocps (with their solve times from /provenance)
  bool load_heuristic = true;     ///< Library::heuristic, when the file has one
  bool load_footprints = true;    ///< Library::footprints, when the file has one
  bool load_bounds = true;        ///< Library::bounds, when the file has one
  /// With load_trajectories: do not read the samples now but set Library::samples_on_demand, which reads
  /// a primitive's samples from the still open file when first asked (withSamples) and checks them then
  /// with these tolerances (validateForPlanning's per-primitive rules; the sample counts are checked up
  /// front). readLibraryImage ignores it (reads everything).
  std::optional<PlanningTolerances> samples_on_demand = std::nullopt;
  /// With load_heuristic: map /heuristic/cost read-only from the file (HeuristicTable::mapped) instead of
  /// copying it, when it is stored as the factory writes it by default (contiguous, unfiltered, float32
  /// little-endian on a little-endian host); else it is read as usual. Validation copies the values from
  /// the file in blocks without touching the mapping, so only the pages a search reads become resident
  /// (the paper library's 19.7 MB table: a few MB). The mapping keeps one file descriptor open; see
  /// MappedFloats for the file's lifetime. readLibraryImage ignores it.
  bool heuristic_in_place = false;

  /// Everything a planner needs: no OCP records.
  static ReadOptions runtime() {
    ReadOptions o;
    o.load_ocps = false;
    return o;
  }
};

/// How writeLibrary() stores the large datasets. Any setting reads back identically; the same Library and
/// options always give the same bytes.
struct WriteOptions {
  /// zlib level 1..9 (with the shuffle filter) for the trajectory and heuristic datasets; 0 = store them
  /// contiguous and uncompressed. Default 0: the paper library is 65 MB instead of 54 MB, but a planner's
  /// start-up reads the heuristic table without inflating it (-20 % of lattice-plan's start-up CPU) and
  /// reads a primitive's samples on demand with one plain read each (schema/README.md, Compression).
  int deflate_level = 0;
};

/// Validates `lib` (see validate.hpp), builds the HDF5 file in memory (checksummed 1.8 format, sealed) and
/// stores it with g2t::common::writeFileAtomically (g2t/common/files.hpp): a regular `path` is written
/// under a temporary name and renamed once complete and synced (stale temporaries of killed writers are
/// removed first); a device or FIFO is written directly; "-" is standard output; "" is refused. On failure
/// (disk full, ...) `path` is untouched and no temporary file is left. Peak memory: about the file's size.
void writeLibrary(const Library& lib, const std::string& path, const WriteOptions& options = {});

/// Reads and fully validates a library held in memory (the bytes of a library file, seal included; used
/// for untrusted input such as fuzzing). `name` is used in messages.
Library readLibraryImage(const void* bytes, std::size_t size, const std::string& name, const ReadOptions& options = {});

/// Reads and fully validates the library at `path`: the seal and the checksummed HDF5 format (an old-format
/// file, superblock version 0, is refused: schema/README.md), format tag, schema version, presence, rank,
/// shape and type of every object, every index, finiteness, the vehicle (model::validate).
Library readLibrary(const std::string& path, const ReadOptions& options = {});

}  // namespace g2t::schema
