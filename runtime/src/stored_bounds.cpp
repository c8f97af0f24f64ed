// The heuristic's per-library bound tables as the library stores them (/bounds, schema/README.md): key,
// computation for the factory, and the choice between the stored and a computed table.
#include <cmath>
#include <cstring>

#include "key_hash.hpp"
#include "g2t/runtime/informed_heuristic.hpp"
#include "g2t/runtime/lateral_bound.hpp"
#include "g2t/runtime/stored_tables.hpp"

namespace g2t::runtime {

uint64_t boundTableKey(const PrimitiveSet& set, const InformedHeuristicOptions& options) {
  detail::KeyHash h(0xbb67ae8584caa73bull);
  h.addInt(kBoundTableVersion);
  h.addInt(options.directions);
  h.addInt(options.lateral_offset_cells);
  const schema::Library& lib = set.library();
  h.add(lib.cost.backward_factor);
  h.add(lib.cost.direction_switch_cost);
  const schema::LatticeInfo& l = lib.lattice;
  h.add(l.resolution_m);
  for (const model::GridVec& g : l.heading_vectors) {
    h.addInt(g.x);
    h.addInt(g.y);
  }
  for (const auto* col : {&l.heading_angles, &l.alpha_e}) {
    h.addInt(static_cast<int64_t>(col->size()));
    for (double x : *col) h.add(x);
  }
  h.addInt(static_cast<int64_t>(set.motions().size()));
  for (const Motion& m : set.motions()) {
    const schema::Primitive& p = lib.primitives[static_cast<std::size_t>(m.primitive)];
    for (int64_t v : {int64_t{m.primitive}, int64_t{p.start_heading}, int64_t{p.start_alpha}, int64_t{m.end_heading},
                      int64_t{m.end_alpha}, int64_t{m.dx}, int64_t{m.dy}, int64_t{m.direction}}) {
      h.addInt(v);
    }
    h.add(m.cost);
    h.add(p.length_m);
    h.add(p.T);
  }
  return h.h;
}

schema::BoundTable computeBoundTable(const PrimitiveSet& set, const InformedHeuristicOptions& options) {
  schema::BoundTable t;
  t.version = kBoundTableVersion;
  t.key = boundTableKey(set, options);
  t.heading_rate = maxHeadingRate(set.library());
  if (options.directions > 0) {
    t.directions = options.directions;
    t.directional = DirectionalBound(set, options.directions, options.construction_threads).table();
  }
  if (options.lateral_offset_cells > 0) {
    const LateralBound lateral(set, options.lateral_offset_cells, options.construction_threads);
    t.lateral_offset_cells = options.lateral_offset_cells;
    t.lateral_tables = lateral.tableCount();
    t.lateral = lateral.tables();
  }
  return t;
}

schema::BoundTable storedBoundTable(const schema::Library& lib, const ContextOptions& options) {
  const PrimitiveSet set(lib, options.validation);
  return computeBoundTable(set, options.informed);
}

const schema::BoundTable* storedBoundsFor(const PrimitiveSet& set, const InformedHeuristicOptions& options) {
  const std::optional<schema::BoundTable>& stored = set.library().bounds;
  if (!stored || stored->version != kBoundTableVersion || stored->key != boundTableKey(set, options)) return nullptr;
  // The stored tables must be the ones these options ask for (the key covers both; this guards a collision).
  if (stored->directions != (options.directions > 0 ? options.directions : 0) ||
      stored->lateral_offset_cells != (options.lateral_offset_cells > 0 ? options.lateral_offset_cells : 0)) {
    return nullptr;
  }
  if (!(std::isfinite(stored->heading_rate))) return nullptr;
  return &*stored;
}

}  // namespace g2t::runtime
