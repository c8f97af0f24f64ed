// Issue 13, factory side: bad configs refused at once (items 2, 3, 8, 9), a full disk is a clean error
// (item 1), exit codes and --version (item 12), `lattice-factory verify` (pass a fresh library, fail a
// damaged one) and the sweep trusting a cached library only after it (item 7); kill -9 faults.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <poll.h>
#include <signal.h>
#include <sys/inotify.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <type_traits>

#include "reseal.hpp"
#include "temp_dir.hpp"
#include "g2t/factory/config.hpp"
#include "g2t/factory/library_check.hpp"
#include "g2t/factory/sweep.hpp"
#include "g2t/runtime/library_loader.hpp"
#include "g2t/runtime/library_validation.hpp"
#include "g2t/schema/library_io.hpp"
#include "g2t/schema/validate.hpp"

namespace g2t::factory {
namespace {

namespace fs = std::filesystem;
const std::string kExe = G2T_FACTORY_EXE;
const std::string kTiny = std::string(G2T_SOURCE_DIR) + "/tests/data/tiny_factory.yaml";
const std::string kPaper = std::string(G2T_SOURCE_DIR) + "/configs/paper.yaml";

fs::path scratch(const std::string& name) {
  // One folder per test process (ctest -j runs this binary's tests as parallel processes), removed at exit.
  static const g2t::testing::TempDir root("g2t_test_reliability");
  const fs::path d = root / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

struct Outcome {
  int rc = -1;
  std::string out;  // stdout and stderr
};
Outcome run(const std::string& command) {
  Outcome r;
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.out.append(buf, n);
  const int status = ::pclose(p);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}
std::string errorOf(const std::string& text) {
  try {
    parseConfig(text, std::string(G2T_SOURCE_DIR) + "/configs/bad.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
std::vector<std::string> names(const fs::path& d) {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(d)) v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

/// Adds `delta` to one stored trajectory value (dataset `ds`, flat element `at`) in place and reseals the
/// file, so that the damage reaches the checks behind the seal (verify's re-simulation, the cache check).
void damage(const std::string& file, const char* ds, std::size_t at, double delta) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t d = H5Dopen2(f, ds, H5P_DEFAULT);
  ASSERT_GE(d, 0);
  const hid_t space = H5Dget_space(d);
  std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  ASSERT_GE(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
  ASSERT_LT(at, v.size());
  v[at] += delta;
  ASSERT_GE(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
  g2t::test::resealLibrary(file);
}

void damageInt(const std::string& file, const char* ds, std::size_t at, int delta) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t d = H5Dopen2(f, ds, H5P_DEFAULT);
  const hid_t space = H5Dget_space(d);
  std::vector<int32_t> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  ASSERT_GE(H5Dread(d, H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
  v.at(at) += delta;
  ASSERT_GE(H5Dwrite(d, H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
  g2t::test::resealLibrary(file);
}

/// A tiny library, built once per test binary run.
const std::string& tinyLibrary() {
  static const std::string path = [] {
    const fs::path d = scratch("tiny");
    const std::string p = (d / "tiny.h5").string();
    const Outcome r = run(kExe + " build " + kTiny + " -o " + p + " -j 2");
    EXPECT_EQ(r.rc, 0) << r.out;
    return p;
  }();
  return path;
}

TEST(Reliability, DevicesAsConfigOrVehicleAreRefusedAtOnce) {  // item 2
  // Without the check the reader grows memory until bad_alloc (a different message) or blocks forever on
  // a FIFO (the ctest timeout); no wall-clock assertion is needed.
  const fs::path never = scratch("devices") / "never.h5";
  const Outcome r = run(kExe + " build /dev/zero -o " + never.string());
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("not a regular file"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(never));
  const std::string msg = errorOf(replaced(slurp(kPaper), "vehicle: vehicles/paper_truck.yaml", "vehicle: /dev/zero"));
  EXPECT_NE(msg.find("not a regular file"), std::string::npos) << msg;
}

TEST(Reliability, HugeCountsAreRefusedAtOnce) {  // item 3
  std::string alphas = "alpha_e: [";
  for (int i = -2000; i <= 2000; ++i) alphas += (i > -2000 ? ", " : "") + std::to_string(i * 1e-4);
  alphas += "]";
  std::string text = replaced(replaced(slurp(kPaper), "trailer_radii_m: [20.0]", alphas), "    straight: true\n", "");
  // Refused by count in the config parser, before any OCP is set up (4001 x 10003 problems would not
  // finish within the test's timeout otherwise).
  EXPECT_NE(errorOf(text).find("4001 alpha_e values: at most 33"), std::string::npos) << errorOf(text).substr(0, 300);
  std::string levels = "levels:\n";
  for (int i = 0; i < 10000; ++i) levels += "    - {turn_radius_m: 24.0, curvature_ramp_L3: 2.0, straight_length_m: 8.0}\n";
  text = replaced(slurp(kPaper), "levels:                            # three complexity levels (Fig. 3), roomiest first\n", levels);
  EXPECT_NE(errorOf(text).find("10003 levels: at most 8"), std::string::npos) << errorOf(text).substr(0, 300);
}

TEST(Reliability, RepeatedKeysAreRefused) {  // item 8
  const std::string text = replaced(slurp(kPaper), "  resolution_m: 0.5", "  resolution_m: 0.5\n  resolution_m: 0.25");
  EXPECT_NE(errorOf(text).find("lattice.resolution_m': is given twice"), std::string::npos) << errorOf(text);
  EXPECT_NE(errorOf(slurp(kPaper) + "name: again\n").find("'name': is given twice"), std::string::npos);
}

TEST(Reliability, ValuesEveryWorkerWouldRejectAreRefused) {  // item 9
  std::string msg = errorOf(replaced(slurp(kPaper), "trailer_radii_m: [20.0]", "trailer_radii_m: [0.01]"));
  EXPECT_NE(msg.find("tighter than the smallest level turn_radius_m"), std::string::npos) << msg;
  msg = errorOf(replaced(slurp(kPaper), "straight_length_m: 8.0", "straight_length_m: 1e12"));
  EXPECT_NE(msg.find("primitives.levels[0].straight_length_m"), std::string::npos) << msg;
  msg = errorOf(replaced(slurp(kPaper), "heuristic_radius_m: 30.0", "heuristic_radius_m: 3000"));
  EXPECT_NE(msg.find("reduction.heuristic_radius_m"), std::string::npos) << msg;
}

TEST(Reliability, ExitCodesAndVersion) {  // item 12
  Outcome r = run(kExe + " --version");
  EXPECT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find("lattice-factory (g2t) "), std::string::npos) << r.out;
  EXPECT_EQ(run(kExe + " build").rc, 64);                    // missing arguments
  EXPECT_EQ(run(kExe + " frobnicate").rc, 64);               // unknown subcommand
  EXPECT_EQ(run(kExe + " build " + kTiny + " -o ''").rc, 1);  // empty output path, named
  r = run(kExe + " build " + kTiny + " -o -");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("not written to standard output"), std::string::npos) << r.out;
  r = run(kExe + " --help");
  EXPECT_NE(r.out.find("Exit codes: 0 done; 1 error"), std::string::npos) << r.out;
  EXPECT_NE(slurp(std::string(G2T_SOURCE_DIR) + "/README.md").find("Exit codes"), std::string::npos);
}

TEST(Reliability, FullDiskIsACleanErrorNotACrash) {  // item 1 (RLIMIT_FSIZE stands in for a full disk)
  const fs::path d = scratch("fsize");
  const std::string out = (d / "lib.h5").string();
  const Outcome r = run("bash -c \"trap '' XFSZ; ulimit -f 8; exec " + kExe + " build " + kTiny + " -o " + out + " -j 1\"");
  EXPECT_EQ(r.rc, 1) << r.out;  // was 139: a segfault in HDF5's cleanup at exit
  EXPECT_NE(r.out.find("file size limit"), std::string::npos) << r.out;
  EXPECT_TRUE(names(d).empty());  // neither the library nor a temporary
}

TEST(Reliability, VerifyPassesAFreshLibraryAndFailsOneChangedValue) {
  const std::string lib = tinyLibrary();
  Outcome r = run(kExe + " verify " + lib);
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("PASSED"), std::string::npos) << r.out;
  const fs::path d = scratch("verify");
  // One steering value in the middle of a trajectory: the re-simulation misses its end.
  fs::copy_file(lib, d / "u.h5");
  damage((d / "u.h5").string(), "/primitives/traj_u", 20, 0.5);
  r = run(kExe + " verify " + (d / "u.h5").string());
  EXPECT_EQ(r.rc, 4) << r.out;
  EXPECT_NE(r.out.find("FAILED"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("end state"), std::string::npos) << r.out;
  // One mid-trajectory state value (beta3 of sample 10): off the re-simulated trajectory.
  fs::copy_file(lib, d / "x.h5");
  damage((d / "x.h5").string(), "/primitives/traj_states", 10 * 7 + 3, 0.02);
  r = run(kExe + " verify " + (d / "x.h5").string());
  EXPECT_EQ(r.rc, 4) << r.out;
  EXPECT_NE(r.out.find("samples"), std::string::npos) << r.out;
  // inspect reads it (schema-valid) - only verify re-simulates.
  EXPECT_EQ(run(kExe + " inspect " + (d / "x.h5").string()).rc, 0);
}

TEST(Reliability, InspectAndThePlannerRefuseTheSameLibraries) {  // item 11
  const fs::path d = scratch("inspect");
  fs::copy_file(tinyLibrary(), d / "dx.h5");
  damageInt((d / "dx.h5").string(), "/primitives/dx", 0, 1);
  // Resolution 1e300 and an asymmetric Phi: one rule set (schema::validateForPlanning) for both readers.
  schema::Library lib = schema::readLibrary(tinyLibrary());
  lib.lattice.resolution_m = 1e300;
  EXPECT_THROW(schema::validateForPlanning(lib), schema::FormatError);
  EXPECT_THROW(runtime::validateLibrary(lib), std::invalid_argument);
  lib = schema::readLibrary(tinyLibrary());
  lib.lattice.alpha_e = {0.0, 0.1};
  lib.lattice.beta3e = {0.0, 0.0};
  lib.lattice.beta2e = {0.0, 0.0};
  EXPECT_THROW(schema::validateForPlanning(lib), schema::FormatError);
  for (const char* f : {"dx.h5"}) {
    const std::string p = (d / f).string();
    EXPECT_THROW(runtime::loadLibrary(p), std::invalid_argument) << f;
    const Outcome r = run(kExe + " inspect " + p);
    EXPECT_EQ(r.rc, 1) << f << ": " << r.out;  // inspect accepted both before
  }
  EXPECT_EQ(run(kExe + " inspect " + tinyLibrary()).rc, 0);
  EXPECT_NO_THROW(runtime::loadLibrary(tinyLibrary()));
}

TEST(Reliability, PlanUsageErrorsAreRefusedBeforeLoading) {  // item 12
  const std::string plan = G2T_PLAN_EXE;
  const std::string sc = std::string(G2T_SOURCE_DIR) + "/configs/scenarios/open_area.scenario.yaml";
  const std::string base = plan + " --library " + tinyLibrary() + " " + sc;
  Outcome r = run(plan + " --version");
  EXPECT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find("lattice-plan (g2t) "), std::string::npos) << r.out;
  EXPECT_EQ(run(plan).rc, 64);
  EXPECT_EQ(run(base + " --json ''").rc, 64);
  const fs::path d = scratch("plan");
  r = run(base + " --json " + (d / "a").string() + " --svg " + (d / "a").string());
  EXPECT_EQ(r.rc, 64) << r.out;
  EXPECT_NE(r.out.find("two different files"), std::string::npos) << r.out;
  EXPECT_EQ(run(base + " --max-time nan").rc, 64);
  EXPECT_EQ(run(base + " --max-expansions 18446744073709551616").rc, 64);
  EXPECT_EQ(run(base + " --max-expansions 18446744073709551615").rc, 64);
  EXPECT_TRUE(names(d).empty());
  r = run(plan + " --help");
  EXPECT_NE(r.out.find("Exit codes: 0 plan found"), std::string::npos) << r.out;
}

TEST(Reliability, SweepRebuildsACachedLibraryWithDamagedTrajectories) {  // item 7
  const fs::path out = scratch("sweep");
  SweepOptions o;
  o.workers = 2;
  o.worker_executable = kExe;
  o.verbose = false;
  const SweepSpec spec = loadSweep(std::string(G2T_SOURCE_DIR) + "/tests/data/tiny_sweep.yaml");
  const auto first = runSweep(spec, out.string(), o);
  ASSERT_EQ(first[0].status, "built");
  damage((out / first[0].file).string(), "/primitives/traj_states", 10 * 7 + 3, 0.02);
  const auto second = runSweep(spec, out.string(), o);
  EXPECT_EQ(second[0].status, "built");  // was "cached": the cache check skipped the trajectories
  EXPECT_EQ(second[1].status, "cached");
  EXPECT_TRUE(checkLibraryFile((out / first[0].file).string()).ok());
}

/// Starts `args` and kills it with SIGKILL at an event of the run, not at a time: the first line of its
/// stderr containing `line_marker` (if not empty), or the nth file created in `watch_dir` whose name
/// contains `file_marker` (if not empty), whichever comes first. True if SIGKILL ended it (it was still
/// running), false if it exited by itself first. Fails the test after 300 s without either.
bool killOnEvent(const std::vector<std::string>& args, const std::string& line_marker, const fs::path& watch_dir,
                 const std::string& file_marker, int nth = 1) {
  int err_pipe[2];
  if (::pipe(err_pipe) != 0) throw std::runtime_error("pipe failed");
  const int watch = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (watch < 0 || (!file_marker.empty() && ::inotify_add_watch(watch, watch_dir.c_str(), IN_CREATE | IN_MOVED_TO) < 0)) {
    throw std::runtime_error("inotify failed for " + watch_dir.string());
  }
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen("/dev/null", "w", stdout);
    ::dup2(err_pipe[1], 2);
    ::close(err_pipe[0]);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(err_pipe[1]);
  std::string text;
  bool fire = false, open = true;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (!fire && open && std::chrono::steady_clock::now() < give_up) {
    pollfd fds[2] = {{err_pipe[0], POLLIN, 0}, {watch, POLLIN, 0}};
    if (::poll(fds, 2, 1000) <= 0) continue;
    if (fds[1].revents & POLLIN) {
      alignas(inotify_event) char buf[4096];
      const ssize_t n = ::read(watch, buf, sizeof buf);
      for (ssize_t at = 0; at < n;) {
        const auto* ev = reinterpret_cast<const inotify_event*>(buf + at);
        if (ev->len > 0 && std::string(ev->name).find(file_marker) != std::string::npos) fire = --nth <= 0;
        at += static_cast<ssize_t>(sizeof(inotify_event) + ev->len);
      }
    }
    if (!fire && (fds[0].revents & (POLLIN | POLLHUP))) {
      char buf[4096];
      const ssize_t n = ::read(err_pipe[0], buf, sizeof buf);
      if (n <= 0) open = false;
      else text.append(buf, static_cast<std::size_t>(n));
      fire = !line_marker.empty() && text.find(line_marker) != std::string::npos;
    }
  }
  EXPECT_TRUE(fire || !open) << "no event within 300 s";
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(err_pipe[0]);
  ::close(watch);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

/// Primitives as numbers (provenance times and hosts differ between runs by design).
std::vector<double> primitiveNumbers(const std::string& path) {
  const schema::Library lib = schema::readLibrary(path);
  std::vector<double> v;
  for (const auto& p : lib.primitives) {
    v.insert(v.end(), {double(p.start_heading), double(p.end_heading), double(p.dx), double(p.dy), p.cost, p.length_m});
    v.insert(v.end(), p.states.begin(), p.states.end());
    v.insert(v.end(), p.u.begin(), p.u.end());
  }
  return v;
}

TEST(Faults, KilledBuildLeavesNothingAndTheRerunIsIdentical) {
  const std::vector<double> reference = primitiveNumbers(tinyLibrary());
  // Killed at events of the run (no wall clock): while the workers solve (after the first OCP's progress
  // line), and as the output's temporary is created (the write under way, or just renamed).
  struct Moment {
    const char* what;
    std::string line, file;
  };
  int killed = 0;
  for (const Moment& m : {Moment{"solving", "progress: 1/", ""}, Moment{"writing", "", "lib.h5.tmp."}}) {
    const fs::path d = scratch("kill_build");
    const std::string out = (d / "lib.h5").string();
    const bool was_running = killOnEvent({kExe, "build", kTiny, "-o", out, "-j", "2"}, m.line, d, m.file);
    killed += was_running;
    if (was_running) {
      // At the output path: nothing, or (killed just after the rename) the complete library; else at
      // most the dead writer's temporary.
      if (fs::exists(out)) {
        EXPECT_EQ(primitiveNumbers(out), reference) << m.what;
      }
      for (const auto& n : names(d)) {
        if (n != "lib.h5") {
          EXPECT_NE(n.find("lib.h5.tmp."), std::string::npos) << n << " (" << m.what << ")";
        }
      }
    }
    const Outcome r = run(kExe + " build " + kTiny + " -o " + out + " -j 2");
    ASSERT_EQ(r.rc, 0) << r.out;
    EXPECT_EQ(names(d), std::vector<std::string>{"lib.h5"}) << m.what;  // the rerun cleaned up
    EXPECT_EQ(primitiveNumbers(out), reference) << m.what;
  }
  EXPECT_EQ(killed, 2);  // both events happen before the build ends
}

TEST(Faults, KilledSweepResumesToTheSameLibraries) {
  const std::string sweep = std::string(G2T_SOURCE_DIR) + "/tests/data/tiny_sweep.yaml";
  const fs::path ref = scratch("kill_sweep_ref");
  ASSERT_EQ(run(kExe + " sweep " + sweep + " -o " + ref.string() + " -j 2").rc, 3);  // point 3 fails by design
  // Killed at events of the run (no wall clock): as the first library's temporary is created, as the
  // second one's is (the first complete), and as the index is written (every library complete). After the
  // index only index.json and the exit remain, so that kill may come too late (seen in a loaded CI run): it
  // need not find the sweep running, and the rerun must give the same libraries either way.
  struct Moment {
    const char* marker;
    int nth;
    bool work_remains;  // solves are still to come after the event: the kill must find the sweep running
  };
  for (const Moment& m : {Moment{".h5.tmp.", 1, true}, Moment{".h5.tmp.", 2, true}, Moment{"index.csv", 1, false}}) {
    const fs::path d = scratch("kill_sweep");
    const bool k = killOnEvent({kExe, "sweep", sweep, "-o", d.string(), "-j", "2"}, "", d, m.marker, m.nth);
    if (m.work_remains) {
      EXPECT_TRUE(k) << "the sweep ended before the kill at file #" << m.nth << " named *" << m.marker << "*";
    }
    for (const auto& n : names(d)) {  // only complete libraries (verified) or temporaries
      if (n.find(".tmp.") != std::string::npos) continue;
      if (n.size() > 3 && n.substr(n.size() - 3) == ".h5") {
        EXPECT_TRUE(checkLibraryFile((d / n).string()).ok()) << n;
      }
    }
    ASSERT_EQ(run(kExe + " sweep " + sweep + " -o " + d.string() + " -j 2").rc, 3);
    EXPECT_EQ(names(d), names(ref));
    for (const auto& n : names(ref)) {
      if (n.size() > 3 && n.substr(n.size() - 3) == ".h5") {
        EXPECT_EQ(primitiveNumbers((d / n).string()), primitiveNumbers((ref / n).string())) << n;
      }
    }
  }
}

}  // namespace
}  // namespace g2t::factory
