#pragma once
/// @file worker_pool.hpp
/// A pool of solver processes, so that OCPs are solved concurrently although Ipopt 3.11 + MUMPS is not
/// thread-safe in one process (coin-or/Ipopt issue 733): each worker is a child process running
/// `<exe> worker`, solving one problem at a time from its stdin. A solve that crashes the worker or
/// exceeds the hard time limit kills only that process; the next solve starts a fresh one.
///
/// solve() is thread-safe. At most `workers` processes exist; a call beyond that waits for a free one, so
/// several builds (e.g. the points of a sweep) can share one pool.

#include <condition_variable>
#include <mutex>
#include <string>
#include <vector>

#include "g2t/factory/worker_protocol.hpp"

namespace g2t::factory {

struct SolveOutcome {
  enum class Kind { kReturned, kCrashed, kTimeout };
  Kind kind = Kind::kReturned;
  ocp::OcpResult result;  ///< valid when kind == kReturned
  std::string detail;     ///< what happened otherwise (signal, exit code)
  double wall_time_s = 0.0;
};

class WorkerPool {
 public:
  /// `exe` is the program to start as `exe worker`. `workers` >= 1.
  WorkerPool(std::string exe, int workers);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  /// Solves one problem in a worker process. `hard_timeout_s`: wall time after which the worker is
  /// killed and the outcome is kTimeout.
  SolveOutcome solve(const SolveRequest& request, double hard_timeout_s);

  int workers() const { return workers_; }

  /// The path of the running executable (/proc/self/exe).
  static std::string selfExecutable();

 private:
  struct Process {
    int pid = -1;
    int to_child = -1;
    int from_child = -1;
  };
  Process spawn();
  static void reap(Process& p, bool kill_first, std::string* detail);
  Process acquire();
  void release(Process p);

  std::string exe_;
  int workers_;
  std::mutex mutex_;
  std::condition_variable released_;
  std::vector<Process> idle_;
  int live_ = 0;  ///< processes idle or in use; never more than workers_
};

}  // namespace g2t::factory
