// WorkspacePool<T>: scratch objects for the tasks of a TBB loop, leased and returned under one mutex.
//
// Why not tbb::enumerable_thread_specific: its elements are written by TBB's workers and destroyed by the
// caller after a join that happens inside libtbb. Debian's libtbb is not built with ThreadSanitizer, so
// that join is invisible to TSan and every such destruction is reported as a race. Here each hand-over
// (worker -> pool -> another worker, and the last return -> the destructor) passes through `mutex_`, an
// ordering TSan sees. A lease per task costs one lock; the tasks using it run milliseconds or longer.
//
// At most as many objects exist as tasks ran at once (<= the arena's threads). Thread safe: acquire()
// from any thread; the pool must outlive its leases.
#pragma once

#include <memory>
#include <mutex>
#include <utility>
#include <vector>

namespace g2t::factory {

template <class T>
class WorkspacePool {
 public:
  // New objects are copies of `prototype`.
  explicit WorkspacePool(T prototype = T()) : prototype_(std::move(prototype)) {}
  ~WorkspacePool() {
    std::lock_guard<std::mutex> lock(mutex_);  // orders every worker's last return before the frees
    free_.clear();
  }
  WorkspacePool(const WorkspacePool&) = delete;
  WorkspacePool& operator=(const WorkspacePool&) = delete;

  // An object for the current task; returned to the pool when the lease is destroyed.
  class Lease {
   public:
    Lease(WorkspacePool& pool, std::unique_ptr<T> object) : pool_(pool), object_(std::move(object)) {}
    ~Lease() { pool_.giveBack(std::move(object_)); }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    T& operator*() const { return *object_; }
    T* operator->() const { return object_.get(); }

   private:
    WorkspacePool& pool_;
    std::unique_ptr<T> object_;
  };

  // Calls f(object) for every object, under the lock; call it only when no lease is out (after the loop).
  template <class F>
  void forEach(F&& f) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const std::unique_ptr<T>& object : free_) f(*object);
  }

  Lease acquire() {
    std::unique_ptr<T> object;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty()) {
        object = std::move(free_.back());
        free_.pop_back();
      }
    }
    if (!object) object = std::make_unique<T>(prototype_);
    return Lease(*this, std::move(object));
  }

 private:
  void giveBack(std::unique_ptr<T> object) {
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(object));
  }

  const T prototype_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<T>> free_;
};

}  // namespace g2t::factory
