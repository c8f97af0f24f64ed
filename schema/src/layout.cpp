// Internal: see layout.hpp.
#include "layout.hpp"

#include "g2t/schema/library.hpp"

namespace g2t::schema::layout {

std::vector<std::pair<const char*, int8_t>> directionMembers() {
  return {{"backward", static_cast<int8_t>(Direction::kBackward)}, {"forward", static_cast<int8_t>(Direction::kForward)}};
}

std::vector<std::pair<const char*, int8_t>> statusMembers() {
  std::vector<std::pair<const char*, int8_t>> m;
  for (OcpStatus s : {OcpStatus::kSolved, OcpStatus::kInfeasible, OcpStatus::kFailed, OcpStatus::kTimeout,
                      OcpStatus::kCrashed, OcpStatus::kRejected}) {
    m.emplace_back(toString(s), static_cast<int8_t>(s));
  }
  return m;
}

h5::Datatype enumType(const std::vector<std::pair<const char*, int8_t>>& members) {
  h5::Datatype t(H5Tenum_create(H5T_STD_I8LE));
  if (!t.valid()) return t;
  for (const auto& [name, value] : members) {
    if (H5Tenum_insert(t.get(), name, &value) < 0) return h5::Datatype();
  }
  return t;
}

}  // namespace g2t::schema::layout
