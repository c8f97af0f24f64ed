// Trajectory samples read from the library file on demand (Library::samples_on_demand).
#include "trajectory_file.hpp"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <stdexcept>

namespace g2t::schema {
namespace detail {
namespace {

class FileTrajectories final : public TrajectorySource {
 public:
  FileTrajectories(const h5::Reader& reader, h5::File file, TrajectoryRows rows, const PlanningTolerances& tol)
      : reader_(reader), file_(std::move(file)), rows_(std::move(rows)), tol_(tol), held_(rows_.offset.size() - 1) {}

  ~FileTrajectories() override {
    const h5::Session session;  // HDF5 identifiers are released under the library's lock
    rows_.t.ds.close();
    rows_.states.ds.close();
    rows_.u.ds.close();
    file_.close();
    for (auto& p : held_) delete p.load(std::memory_order_relaxed);
  }

  const Primitive& primitive(const Library& lib, std::size_t i) const override {
    if (i >= held_.size() || i >= lib.primitives.size()) {
      throw std::out_of_range("primitive " + std::to_string(i) + " of " + std::to_string(held_.size()));
    }
    if (const Primitive* p = held_[i].load(std::memory_order_acquire)) return *p;
    const std::lock_guard<std::mutex> lock(mutex_);
    if (const Primitive* p = held_[i].load(std::memory_order_relaxed)) return *p;
    auto p = std::make_unique<Primitive>(lib.primitives[i]);
    const hsize_t row0 = rows_.offset[i], n = rows_.offset[i + 1] - row0;
    p->t.resize(n);
    p->u.resize(n);
    p->states.resize(7 * n);
    {
      const h5::Session session;
      reader_.readRows(rows_.t, row0, n, H5T_NATIVE_DOUBLE, p->t.data());
      reader_.readRows(rows_.states, row0, n, H5T_NATIVE_DOUBLE, p->states.data());
      reader_.readRows(rows_.u, row0, n, H5T_NATIVE_DOUBLE, p->u.data());
    }
    validatePrimitiveSamples(lib, *p, i, row0, reader_.file(), tol_);
    held_[i].store(p.get(), std::memory_order_release);
    ++count_;
    return *p.release();
  }

  void holdAll(const Library& lib) const override {
    constexpr hsize_t kBatchRows = hsize_t{1} << 16;
    const std::size_t P = std::min(held_.size(), lib.primitives.size());
    const std::lock_guard<std::mutex> lock(mutex_);
    std::vector<double> t, states, u;
    for (std::size_t first = 0; first < P;) {
      if (held_[first].load(std::memory_order_relaxed)) {
        ++first;
        continue;
      }
      std::size_t last = first + 1;  // batch [first, last) of primitives not held, about kBatchRows rows
      while (last < P && !held_[last].load(std::memory_order_relaxed) &&
             rows_.offset[last + 1] - rows_.offset[first] <= kBatchRows) {
        ++last;
      }
      const hsize_t row0 = rows_.offset[first], n = rows_.offset[last] - row0;
      t.resize(n);
      u.resize(n);
      states.resize(7 * n);
      {
        const h5::Session session;
        reader_.readRows(rows_.t, row0, n, H5T_NATIVE_DOUBLE, t.data());
        reader_.readRows(rows_.states, row0, n, H5T_NATIVE_DOUBLE, states.data());
        reader_.readRows(rows_.u, row0, n, H5T_NATIVE_DOUBLE, u.data());
      }
      for (std::size_t i = first; i < last; ++i) {
        auto p = std::make_unique<Primitive>(lib.primitives[i]);
        const auto b = static_cast<std::ptrdiff_t>(rows_.offset[i] - row0), e = static_cast<std::ptrdiff_t>(rows_.offset[i + 1] - row0);
        p->t.assign(t.begin() + b, t.begin() + e);
        p->u.assign(u.begin() + b, u.begin() + e);
        p->states.assign(states.begin() + 7 * b, states.begin() + 7 * e);
        validatePrimitiveSamples(lib, *p, i, rows_.offset[i], reader_.file(), tol_);
        held_[i].store(p.release(), std::memory_order_release);
        ++count_;
      }
      first = last;
    }
  }

  std::size_t samples(std::size_t i) const override {
    if (i >= held_.size()) throw std::out_of_range("primitive " + std::to_string(i) + " of " + std::to_string(held_.size()));
    return rows_.offset[i + 1] - rows_.offset[i];
  }

  std::size_t held() const override { return count_.load(); }

 private:
  h5::Reader reader_;
  h5::File file_;
  TrajectoryRows rows_;
  PlanningTolerances tol_;
  mutable std::vector<std::atomic<const Primitive*>> held_;  // owned; set once each
  mutable std::atomic<std::size_t> count_{0};
  mutable std::mutex mutex_;
};

}  // namespace

std::shared_ptr<const TrajectorySource> fileTrajectories(const h5::Reader& reader, h5::File file, TrajectoryRows rows,
                                                         const PlanningTolerances& tol) {
  return std::make_shared<FileTrajectories>(reader, std::move(file), std::move(rows), tol);
}

}  // namespace detail

const Primitive& withSamples(const Library& lib, std::size_t i) {
  if (i >= lib.primitives.size()) {
    throw std::out_of_range("primitive " + std::to_string(i) + " of " + std::to_string(lib.primitives.size()));
  }
  return lib.samples_on_demand ? lib.samples_on_demand->primitive(lib, i) : lib.primitives[i];
}

void holdAllSamples(const Library& lib) {
  if (lib.samples_on_demand) lib.samples_on_demand->holdAll(lib);
}

std::size_t sampleCount(const Library& lib, std::size_t i) {
  if (i >= lib.primitives.size()) {
    throw std::out_of_range("primitive " + std::to_string(i) + " of " + std::to_string(lib.primitives.size()));
  }
  return lib.samples_on_demand ? lib.samples_on_demand->samples(i) : lib.primitives[i].samples();
}

}  // namespace g2t::schema
