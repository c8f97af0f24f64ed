// Solver worker processes: spawn, hand out, time out, restart. See worker_pool.hpp.
#include "g2t/factory/worker_pool.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace g2t::factory {
namespace {
using Clock = std::chrono::steady_clock;

/// Waits until fd is readable or the deadline passes. Returns false on time-out.
bool waitReadable(int fd, Clock::time_point deadline) {
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) return false;
    pollfd p{fd, POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(std::min<long long>(left, 1000)));
    if (r > 0) return true;  // data, or hang-up (read then sees end of file)
    if (r < 0 && errno != EINTR) throw std::runtime_error(std::string("poll failed: ") + std::strerror(errno));
  }
}
}  // namespace

WorkerPool::WorkerPool(std::string exe, int workers) : exe_(std::move(exe)), workers_(workers) {
  if (workers < 1) throw std::invalid_argument("worker count " + std::to_string(workers) + ": must be >= 1");
  if (::access(exe_.c_str(), X_OK) != 0) throw std::invalid_argument("worker executable '" + exe_ + "' is not executable");
  ::signal(SIGPIPE, SIG_IGN);  // a dead worker must not kill the factory; writes then fail with EPIPE
}

WorkerPool::~WorkerPool() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (Process& p : idle_) reap(p, false, nullptr);
}

std::string WorkerPool::selfExecutable() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw std::runtime_error("cannot resolve /proc/self/exe");
  return std::string(buf, static_cast<std::size_t>(n));
}

WorkerPool::Process WorkerPool::spawn() {
  int in_pipe[2], out_pipe[2];
  if (::pipe2(in_pipe, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
  if (::pipe2(out_pipe, O_CLOEXEC) != 0) {
    ::close(in_pipe[0]);
    ::close(in_pipe[1]);
    throw std::runtime_error("pipe failed");
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, in_pipe[0], 0);
  posix_spawn_file_actions_adddup2(&fa, out_pipe[1], 1);
  std::string arg0 = exe_, arg1 = "worker";
  char* argv[] = {arg0.data(), arg1.data(), nullptr};
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, exe_.c_str(), &fa, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(in_pipe[0]);
  ::close(out_pipe[1]);
  if (rc != 0) {
    ::close(in_pipe[1]);
    ::close(out_pipe[0]);
    throw std::runtime_error("cannot start worker '" + exe_ + "': " + std::strerror(rc));
  }
  return {pid, in_pipe[1], out_pipe[0]};
}

void WorkerPool::reap(Process& p, bool kill_first, std::string* detail) {
  if (p.pid < 0) return;
  if (p.to_child >= 0) ::close(p.to_child);  // end of file: an idle worker exits by itself
  if (kill_first) ::kill(p.pid, SIGKILL);
  int status = 0;
  while (::waitpid(p.pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (p.from_child >= 0) ::close(p.from_child);
  if (detail) {
    if (WIFSIGNALED(status)) {
      *detail = std::string("worker killed by signal ") + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
    } else if (WIFEXITED(status)) {
      *detail = "worker exited with code " + std::to_string(WEXITSTATUS(status));
    }
  }
  p = Process{};
}

WorkerPool::Process WorkerPool::acquire() {
  std::unique_lock<std::mutex> lock(mutex_);
  released_.wait(lock, [&] { return !idle_.empty() || live_ < workers_; });
  if (!idle_.empty()) {
    Process p = idle_.back();
    idle_.pop_back();
    return p;
  }
  ++live_;
  lock.unlock();
  try {
    return spawn();
  } catch (...) {
    lock.lock();
    --live_;
    released_.notify_one();
    throw;
  }
}

void WorkerPool::release(Process p) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (p.pid >= 0) {
      idle_.push_back(p);
    } else {
      --live_;  // the process died or was killed; a new one may be started
    }
  }
  released_.notify_one();
}

SolveOutcome WorkerPool::solve(const SolveRequest& request, double hard_timeout_s) {
  const auto start = Clock::now();
  SolveOutcome out;
  Process p = acquire();
  const auto deadline = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(hard_timeout_s));
  auto finish = [&](SolveOutcome::Kind kind, bool kill) {
    out.kind = kind;
    std::string detail;
    reap(p, kill, &detail);
    release(p);  // p is now empty: frees the slot
    if (out.detail.empty()) out.detail = detail;
    out.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
    return out;
  };
  if (!writeFrame(p.to_child, encode(request))) return finish(SolveOutcome::Kind::kCrashed, true);
  if (!waitReadable(p.from_child, deadline)) {
    out.detail = "no answer within " + std::to_string(hard_timeout_s) + " s; worker killed";
    return finish(SolveOutcome::Kind::kTimeout, true);
  }
  std::vector<uint8_t> frame;
  try {
    if (!readFrame(p.from_child, frame)) return finish(SolveOutcome::Kind::kCrashed, false);
    out.result = decodeResult(frame);
  } catch (const std::exception& e) {
    out.detail = e.what();
    return finish(SolveOutcome::Kind::kCrashed, true);
  }
  out.kind = SolveOutcome::Kind::kReturned;
  out.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  release(p);
  return out;
}

}  // namespace g2t::factory
