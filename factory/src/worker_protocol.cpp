// Binary encoding of solve requests and results, and the worker loop. See worker_protocol.hpp.
#include "g2t/factory/worker_protocol.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <type_traits>

namespace g2t::factory {
namespace {

constexpr uint32_t kMagic = 0x47325457;  // "G2TW"
constexpr uint32_t kVersion = 2;
constexpr uint64_t kMaxFrame = 64u << 20;  // no legitimate message comes near this

class Out {
 public:
  template <typename T> void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const uint8_t*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof(T));
  }
  void putVector(const std::vector<double>& v) {
    put<uint64_t>(v.size());
    for (double d : v) put(d);
  }
  std::vector<uint8_t> bytes;
};

class In {
 public:
  explicit In(const std::vector<uint8_t>& b) : bytes_(b) {}
  template <typename T> T get() {
    if (pos_ + sizeof(T) > bytes_.size()) throw std::runtime_error("worker message truncated");
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::vector<double> getVector() {
    const auto n = get<uint64_t>();
    if (n > (bytes_.size() - pos_) / sizeof(double)) throw std::runtime_error("worker message vector too long");
    std::vector<double> v(n);
    for (auto& d : v) d = get<double>();
    return v;
  }
  void finish() const {
    if (pos_ != bytes_.size()) throw std::runtime_error("worker message has trailing bytes");
  }

 private:
  const std::vector<uint8_t>& bytes_;
  std::size_t pos_ = 0;
};

void putState(Out& o, const model::State<double>& x) {
  for (int i = 0; i < model::kStateDim; ++i) o.put(x(i));
}
model::State<double> getState(In& in) {
  model::State<double> x;
  for (int i = 0; i < model::kStateDim; ++i) x(i) = in.get<double>();
  return x;
}

bool writeAll(int fd, const uint8_t* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

/// Reads exactly n bytes; returns the number read before end of file.
std::size_t readAll(int fd, uint8_t* p, std::size_t n) {
  std::size_t got = 0;
  while (got < n) {
    const ssize_t r = ::read(fd, p + got, n - got);
    if (r < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("worker pipe read failed: ") + std::strerror(errno));
    }
    if (r == 0) break;
    got += static_cast<std::size_t>(r);
  }
  return got;
}

}  // namespace

std::vector<uint8_t> encode(const SolveRequest& r) {
  Out o;
  o.put(kVersion);
  o.put(r.spec.geometry);  // plain structs of doubles
  o.put(r.spec.limits);
  putState(o, r.spec.x0);
  putState(o, r.spec.xf);
  const auto& op = r.options;
  o.put(op.intervals);
  o.put(op.time_weight);
  o.put(op.T_min);
  o.put(op.T_max);
  o.put(op.tol);
  o.put(op.constr_viol_tol);
  o.put(op.acceptable_tol);
  o.put(op.acceptable_constr_viol_tol);
  o.put(op.acceptable_iter);
  o.put(op.max_iter);
  o.put(op.stall_window);
  o.put(op.max_cpu_time_s);
  o.put(op.guess.shape);
  o.put(op.guess.tangent_scale);
  return o.bytes;
}

SolveRequest decodeRequest(const std::vector<uint8_t>& bytes) {
  In in(bytes);
  if (in.get<uint32_t>() != kVersion) throw std::runtime_error("worker protocol version mismatch");
  SolveRequest r;
  r.spec.geometry = in.get<model::Geometry>();
  r.spec.limits = in.get<model::Limits>();
  r.spec.x0 = getState(in);
  r.spec.xf = getState(in);
  auto& op = r.options;
  op.intervals = in.get<int>();
  op.time_weight = in.get<double>();
  op.T_min = in.get<double>();
  op.T_max = in.get<double>();
  op.tol = in.get<double>();
  op.constr_viol_tol = in.get<double>();
  op.acceptable_tol = in.get<double>();
  op.acceptable_constr_viol_tol = in.get<double>();
  op.acceptable_iter = in.get<int>();
  op.max_iter = in.get<int>();
  op.stall_window = in.get<int>();
  op.max_cpu_time_s = in.get<double>();
  op.guess.shape = in.get<ocp::GuessShape>();
  op.guess.tangent_scale = in.get<double>();
  in.finish();
  return r;
}

std::vector<uint8_t> encode(const ocp::OcpResult& r) {
  Out o;
  o.put(kVersion);
  o.put<uint8_t>(r.converged);
  o.put(r.ipopt_status);
  o.put<uint8_t>(r.infeasible);
  o.put(r.iterations);
  o.put(r.objective);
  o.put(r.T);
  o.put(r.solve_time_s);
  o.put(r.intervals);
  o.putVector(r.t);
  o.putVector(r.states);
  o.putVector(r.u);
  return o.bytes;
}

ocp::OcpResult decodeResult(const std::vector<uint8_t>& bytes) {
  In in(bytes);
  if (in.get<uint32_t>() != kVersion) throw std::runtime_error("worker protocol version mismatch");
  ocp::OcpResult r;
  r.converged = in.get<uint8_t>() != 0;
  r.ipopt_status = in.get<int>();
  r.infeasible = in.get<uint8_t>() != 0;
  r.iterations = in.get<int>();
  r.objective = in.get<double>();
  r.T = in.get<double>();
  r.solve_time_s = in.get<double>();
  r.intervals = in.get<int>();
  r.t = in.getVector();
  r.states = in.getVector();
  r.u = in.getVector();
  in.finish();
  if (r.states.size() != r.t.size() * model::kStateDim || r.u.size() != r.t.size()) {
    throw std::runtime_error("worker result has inconsistent sizes");
  }
  return r;
}

bool writeFrame(int fd, const std::vector<uint8_t>& payload) {
  uint8_t header[12];
  const uint64_t n = payload.size();
  std::memcpy(header, &kMagic, 4);
  std::memcpy(header + 4, &n, 8);
  return writeAll(fd, header, sizeof header) && writeAll(fd, payload.data(), payload.size());
}

bool readFrame(int fd, std::vector<uint8_t>& payload) {
  uint8_t header[12];
  const std::size_t got = readAll(fd, header, sizeof header);
  if (got == 0) return false;
  if (got != sizeof header) throw std::runtime_error("worker frame header torn");
  uint32_t magic;
  uint64_t n;
  std::memcpy(&magic, header, 4);
  std::memcpy(&n, header + 4, 8);
  if (magic != kMagic) throw std::runtime_error("worker frame has a foreign magic number");
  if (n > kMaxFrame) throw std::runtime_error("worker frame too large");
  payload.resize(n);
  if (readAll(fd, payload.data(), n) != n) throw std::runtime_error("worker frame payload torn");
  return true;
}

int runWorker(int in_fd, int out_fd) {
  std::vector<uint8_t> frame;
  try {
    while (readFrame(in_fd, frame)) {
      const SolveRequest req = decodeRequest(frame);
      const ocp::OcpResult res = ocp::solve(req.spec, req.options);
      if (!writeFrame(out_fd, encode(res))) return 3;
    }
  } catch (const std::exception& e) {
    const std::string msg = std::string("lattice-factory worker: ") + e.what() + "\n";
    (void)!::write(2, msg.data(), msg.size());
    return 2;
  }
  return 0;
}

}  // namespace g2t::factory
