// End to end on a tiny lattice: solve in worker processes, verify, assemble, write; the library does not
// depend on the worker count; stored controls re-integrate to the stored end states; backward primitives
// retrace forward ones (Theorem 1); crashing and hanging workers are recorded, not fatal.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "temp_dir.hpp"
#include "g2t/factory/build.hpp"
#include "g2t/factory/ocp/ocp.hpp"
#include "g2t/model/integrate.hpp"
#include "g2t/schema/library_io.hpp"
#include "plan_check.hpp"

using namespace g2t;
using namespace g2t::factory;

namespace {
const std::string kTiny = std::string(G2T_SOURCE_DIR) + "/tests/data/tiny_factory.yaml";
const std::string kExe = G2T_FACTORY_EXE;

schema::Library build(int workers, const std::string& exe = kExe, double time_limit = -1) {
  FactoryConfig c = loadConfig(kTiny);
  if (time_limit > 0) c.solver.time_limit_s = time_limit;
  BuildOptions o;
  o.workers = workers;
  o.worker_executable = exe;
  return buildLibrary(c, o);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// A directory unique to this process (mkdtemp), removed at exit: two runs at once do not collide.
const std::filesystem::path& tempDir() {
  static const g2t::testing::TempDir dir("g2t_test_build");
  return dir.path();
}

std::string tempPath(const std::string& name) { return (tempDir() / name).string(); }

std::string script(const std::string& name, const std::string& body) {
  const std::string p = tempPath(name);
  std::ofstream(p) << "#!/bin/sh\n" << body << "\n";
  std::filesystem::permissions(p, std::filesystem::perms::owner_all);
  return p;
}

/// A primitive's control, interpolated as the transcription defines it (quadratic per interval).
double controlOf(const schema::Primitive& p, double t) {
  ocp::OcpResult r;
  r.t = p.t;
  r.u = p.u;
  r.T = p.T;
  r.intervals = static_cast<int>((p.t.size() - 1) / 2);
  return ocp::controlAt(r, t);
}

model::State<double> sample(const schema::Primitive& p, std::size_t j) {
  model::State<double> x;
  for (int i = 0; i < 7; ++i) x(i) = p.state(j, i);
  return x;
}
}  // namespace

TEST(Build, TinyLatticeSolvesAndIsIndependentOfWorkerCount) {
  const schema::Library a = build(1);
  const schema::Library b = build(2);
  ASSERT_EQ(a.ocps.size(), 2u);  // straight and one 90-degree turn; the other turn is its mirror image
  for (const auto& o : a.ocps) EXPECT_EQ(o.status, schema::OcpStatus::kSolved) << schema::toString(o.status);
  // 4 start headings x (straight, left, right) x (forward, backward).
  EXPECT_EQ(a.primitives.size(), 24u);
  EXPECT_EQ(a.provenance.workers, 1);
  EXPECT_EQ(b.provenance.workers, 2);
  // Same bytes once the provenance (times, host, workers, solve times) is made equal.
  schema::Library b2 = b;
  b2.provenance = a.provenance;
  for (std::size_t i = 0; i < b2.ocps.size(); ++i) b2.ocps[i].solve_time_s = a.ocps[i].solve_time_s;
  const std::string pa = tempPath("a.h5"), pb = tempPath("b.h5");
  schema::writeLibrary(a, pa);
  schema::writeLibrary(b2, pb);
  EXPECT_EQ(slurp(pa), slurp(pb));
  EXPECT_EQ(a.provenance.config_sha256.size(), 64u);
  EXPECT_NE(a.provenance.config_text.find("resolution_m"), std::string::npos);
}

TEST(Build, StoredControlsReintegrateToTheStoredEndState) {
  const schema::Library lib = build(2);
  const double r = lib.lattice.resolution_m;
  for (const auto& p : lib.primitives) {
    const std::size_t n = p.samples();
    const model::State<double> start = sample(p, 0);
    EXPECT_EQ(start(model::kX3), 0.0);
    EXPECT_EQ(start(model::kY3), 0.0);
    EXPECT_NEAR(start(model::kTheta3), lib.lattice.heading_angles[p.start_heading], 1e-12);
    const model::State<double> end = sample(p, n - 1);
    EXPECT_NEAR(end(model::kX3), p.dx * r, 1e-6);
    EXPECT_NEAR(end(model::kY3), p.dy * r, 1e-6);
    EXPECT_NEAR(std::remainder(end(model::kTheta3) - lib.lattice.heading_angles[p.end_heading], 2 * M_PI), 0.0, 1e-6);
    const double v = p.direction == schema::Direction::kForward ? 1.0 : -1.0;
    model::State<double> x, target;
    if (v > 0) {
      // Forward: from the start with the stored control.
      x = model::integrate(lib.vehicle.geometry, start, p.T, +1.0, [&](double t) { return controlOf(p, t); }, 1e-3);
      target = end;
    } else {
      // Backward motion is unstable (open-loop errors grow like a jack-knife: that is why the paper uses
      // Theorem 1), so check the stored backward trajectory in its stable direction: run time backwards
      // from its end, i.e. v = +1 with u(T - t) and omega negated. That must land on its start.
      model::State<double> e = end;
      e(model::kOmega) = -e(model::kOmega);
      x = model::integrate(lib.vehicle.geometry, e, p.T, +1.0, [&](double t) { return controlOf(p, p.T - t); }, 1e-3);
      target = start;
    }
    for (int i : {model::kX3, model::kY3, model::kTheta3, model::kBeta3, model::kBeta2, model::kAlpha}) {
      EXPECT_NEAR(x(i), target(i), 1e-3) << "state " << i << ", direction " << v;
    }
    // Independently of the production check (another formulation - eq. (1) driven by the steering
    // profile, not the 7-state system driven by u -, its own RK4 with a 5x finer step, compared at every
    // stored sample, not only the end): tests/support/plan_check.hpp. Backward in its stable direction.
    const bool backward = v < 0;
    const std::size_t from = backward ? n - 1 : 0;
    test_support::RigPose x0{p.state(from, 0), p.state(from, 1), p.state(from, 2), p.state(from, 3), p.state(from, 4)};
    double worst_pos = 0.0, worst_ang = 0.0;
    test_support::resimulate(
        lib.vehicle.geometry, p, x0, 2e-4, backward, [](double, const test_support::RigPose&, double) {},
        [&](std::size_t i, const test_support::RigPose& q) {
          worst_pos = std::max(worst_pos, std::hypot(q.x3 - p.state(i, 0), q.y3 - p.state(i, 1)));
          for (int k : {2, 3, 4}) {
            worst_ang = std::max(worst_ang, std::abs((k == 2 ? q.theta3 : k == 3 ? q.beta3 : q.beta2) - p.state(i, k)));
          }
        });
    EXPECT_LE(worst_pos, 1e-3) << "primitive with dx " << p.dx << ", dy " << p.dy << ", direction " << v;
    EXPECT_LE(worst_ang, 1e-3) << "primitive with dx " << p.dx << ", dy " << p.dy << ", direction " << v;
    EXPECT_NEAR(p.cost, p.length_m * (v > 0 ? 1.0 : lib.cost.backward_factor), 1e-12);
  }
}

TEST(Build, BackwardPrimitivesRetraceForwardOnes) {
  const schema::Library lib = build(1);
  for (const auto& f : lib.primitives) {
    if (f.direction != schema::Direction::kForward) continue;
    const schema::Primitive* b = nullptr;
    for (const auto& q : lib.primitives) {
      if (q.direction == schema::Direction::kBackward && q.start_heading == f.end_heading && q.dx == -f.dx && q.dy == -f.dy &&
          q.end_heading == f.start_heading && q.ocp == f.ocp) {
        b = &q;
      }
    }
    ASSERT_NE(b, nullptr);
    const std::size_t n = f.samples();
    ASSERT_EQ(b->samples(), n);
    EXPECT_EQ(b->length_m, f.length_m);
    for (std::size_t j = 0; j < n; ++j) {
      // Same path, reversed in time, translated to start at the origin.
      EXPECT_NEAR(b->state(j, 0), f.state(n - 1 - j, 0) - f.dx * lib.lattice.resolution_m, 1e-9);
      EXPECT_NEAR(b->state(j, 1), f.state(n - 1 - j, 1) - f.dy * lib.lattice.resolution_m, 1e-9);
      // theta3 may be shifted by a multiple of 2 pi (the backward primitive starts at its heading's angle).
      EXPECT_NEAR(std::remainder(b->state(j, model::kTheta3) - f.state(n - 1 - j, model::kTheta3), 2 * M_PI), 0.0, 1e-12)
          << "sample " << j;
      for (int k : {model::kBeta3, model::kBeta2, model::kAlpha}) {
        EXPECT_EQ(b->state(j, k), f.state(n - 1 - j, k)) << "state " << k << ", sample " << j;
      }
      EXPECT_NEAR(b->t[j], f.T - f.t[n - 1 - j], 1e-9) << "sample " << j;
      EXPECT_EQ(b->state(j, model::kOmega), -f.state(n - 1 - j, model::kOmega));
      EXPECT_EQ(b->u[j], f.u[n - 1 - j]);
    }
  }
}

TEST(Build, CrashingWorkersAreRecordedAndTheRunGoesOn) {
  const schema::Library lib = build(2, script("crash.sh", "kill -SEGV $$"));
  ASSERT_EQ(lib.ocps.size(), 2u);
  for (const auto& o : lib.ocps) EXPECT_EQ(o.status, schema::OcpStatus::kCrashed);
  EXPECT_TRUE(lib.primitives.empty());
  EXPECT_EQ(lib.provenance.failed, 2);
}

TEST(Build, HangingWorkersTimeOut) {
  const schema::Library lib = build(2, script("hang.sh", "exec sleep 60"), 0.2);  // hard limit 2 * 0.2 + 1 s
  ASSERT_EQ(lib.ocps.size(), 2u);
  for (const auto& o : lib.ocps) {
    EXPECT_EQ(o.status, schema::OcpStatus::kTimeout);
    // The worker sleeps 60 s; the hard limit (2 x 0.2 + 1 s) ended it far earlier (a 40x margin, not a
    // timing measurement).
    EXPECT_LT(o.solve_time_s, 30.0);
  }
}

TEST(Build, MissingWorkerExecutableIsAClearError) {
  EXPECT_THROW(build(1, "/nonexistent/worker"), std::invalid_argument);
}
