// bench_yards: the cluttered-yard benchmark (issue 15). For every yard class of the seeds file
// (bench/yards/seeds.txt: "class base_seed count" lines) it generates the instances (yard_generator.hpp),
// writes each as ROS map + scenario files and loads them back through the project's loaders, then plans
// with
//   ours      the default Planner (every admissible bound, lazy edges);
//   paper     the paper's method: look-up table + straight line only, eager edge checks;
//   reference on every --check-every'th instance: the paper's method again with a large limit
//             (--check-max-exp expansions, --check-limit-s): none of the informed bounds under test, so its found /
//             no_path (it exhausts the reachable lattice first) and its optimal cost check ours. (A
//             straight-line-only A* - the plain exhaustive search - hits even a 60 s limit on most of these
//             200 m maps.)
// and reports per class: instances, found / no_path / other, success rate on reachable instances
// (reachable = some planner found a plan), median / p95 / max planning time (search + per-goal
// heuristic preparation; the per-map checker is reported apart) and expansions over found instances,
// the time to decide no_path, the ratio ours / paper on instances both found (median and p95 of the
// per-instance ratio), and the reference check (outcomes agree, costs equal within 1e-6).
//
// Usage: bench_yards [--library F] [--seeds F] [--classes a,b] [--count N] [--check-every K]
//        [--check-limit-s S] [--paper-every K] [--paper-limit-s S] [--files DIR] [--generate-only]
//        [--weight W] [--our-limit-s S] [--paper-max-exp N] [--check-max-exp N] [--md F] [--csv F]
//        [--instances-csv F] [--heading-after N] [--heading-nodes N] [--our-max-exp N] [--shard I/N]
//        [--fold F1,F2,...]
// --shard I/N plans only the instances whose index within their class is I modulo N (0 <= I < N; the
// paper's method and the reference keep their --paper-every / --check-every rule on that index), so that N
// processes with the same arguments but I cover the run once; --fold reads the --instances-csv files of such
// shards (or of any runs) and prints the per-class table of their union without planning
// (bench/yards/full_run.sh is the full run on both cores).
// --our-max-exp N stops ours after N expansions (default: no expansion limit, only --our-limit-s): an
// expansion limit stops the same searches on a loaded and an idle machine, a wall limit does not.
// --heading-after / --heading-nodes set ours' InformedHeuristicOptions::heading_obstacle_after / _nodes
// (the heading-aware obstacle bound; --heading-nodes 0 turns it off, for side-by-side runs).
// Times: wall (the search's own clock: search + per-goal preparation) and the thread CPU time of the whole
// plan() call; on a shared machine CPU time is the figure to compare, wall time includes waiting for a core.
// --weight W runs ours in the bounded-suboptimal mode (cost <= W x optimum); the reference check then
// accepts costs in [optimum, W x optimum].
// Exit status: 0 when every checked outcome agrees, 1 on a disagreement, 2 on bad arguments / input.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "g2t/io/map_loader.hpp"
#include "g2t/io/scenario_loader.hpp"
#include "g2t/runtime/library_loader.hpp"
#include "g2t/runtime/planner.hpp"
#include "g2t/runtime/planner_access.hpp"
#include "yard_generator.hpp"

using namespace g2t;
using runtime::PlanResult;
using runtime::PlanStatus;
using runtime::Planner;
using runtime::PlannerOptions;

namespace {

struct Args {
  std::string library = std::getenv("G2T_LIBRARY") && *std::getenv("G2T_LIBRARY") ? std::getenv("G2T_LIBRARY")
                                                                                 : "/work/libs/paper.h5";
  std::string seeds = std::string(G2T_SOURCE_DIR) + "/bench/yards/seeds.txt";
  std::vector<std::string> classes;  // empty: all in the seeds file
  int count = -1;                    // -1: the seeds file's
  int check_every = 50;
  double check_limit_s = 600.0;
  int paper_every = 10;
  double paper_limit_s = 120.0;
  std::string files;  // empty: a temporary directory, removed at the end
  bool generate_only = false;
  double weight = 1.0;  // ours: PlannerOptions::suboptimality_bound
  double heading_after = static_cast<double>(g2t::runtime::InformedHeuristicOptions{}.heading_obstacle_after);
  double heading_nodes = static_cast<double>(g2t::runtime::InformedHeuristicOptions{}.heading_obstacle_nodes);
  double our_limit_s = 5.0;
  double our_max_exp = 0;  // 0: the planner's default (no practical expansion limit)
  // Expansion limits of the paper's method and the reference: unlike wall-time limits, they stop the same
  // searches on a loaded and an idle machine.
  double paper_max_exp = 30000, check_max_exp = 150000;  // ours: SearchLimits::max_time_s (the Planner's default)
  std::string md, csv, instances_csv;
  int shard = 0, shards = 1;
  std::vector<std::string> fold;  // instance CSVs to summarise instead of planning
};

[[noreturn]] void usage(const std::string& msg) {
  std::cerr << "bench_yards: " << msg << "\n"
            << "usage: bench_yards [--library F] [--seeds F] [--classes a,b] [--count N] [--check-every K]\n"
               "       [--check-limit-s S] [--paper-every K] [--paper-limit-s S] [--files DIR] [--generate-only]\n"
               "       [--weight W] [--our-limit-s S] [--paper-max-exp N] [--check-max-exp N] [--md F] [--csv F]\n"
               "       [--instances-csv F] [--heading-after N] [--heading-nodes N] [--our-max-exp N] [--shard I/N]\n"
               "       [--fold F1,F2,...]\n";
  std::exit(2);
}

double number(const std::string& flag, const std::string& v, double lo) {
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end || !std::isfinite(d) || d < lo) usage(flag + " " + v + ": expected a number >= " + std::to_string(lo));
  return d;
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) usage(f + " needs a value");
      return argv[++i];
    };
    if (f == "--library") a.library = val();
    else if (f == "--seeds") a.seeds = val();
    else if (f == "--classes") {
      std::stringstream ss(val());
      for (std::string c; std::getline(ss, c, ',');) a.classes.push_back(c);
    } else if (f == "--count") a.count = static_cast<int>(number(f, val(), 1));
    else if (f == "--check-every") a.check_every = static_cast<int>(number(f, val(), 0));
    else if (f == "--check-limit-s") a.check_limit_s = number(f, val(), 1e-3);
    else if (f == "--paper-every") a.paper_every = static_cast<int>(number(f, val(), 0));
    else if (f == "--paper-limit-s") a.paper_limit_s = number(f, val(), 1e-3);
    else if (f == "--files") a.files = val();
    else if (f == "--generate-only") a.generate_only = true;
    else if (f == "--weight") a.weight = number(f, val(), 1.0);
    else if (f == "--heading-after") a.heading_after = number(f, val(), 1);
    else if (f == "--heading-nodes") a.heading_nodes = number(f, val(), 0);
    else if (f == "--our-limit-s") a.our_limit_s = number(f, val(), 1e-3);
    else if (f == "--our-max-exp") a.our_max_exp = number(f, val(), 1);
    else if (f == "--paper-max-exp") a.paper_max_exp = number(f, val(), 1);
    else if (f == "--check-max-exp") a.check_max_exp = number(f, val(), 1);
    else if (f == "--md") a.md = val();
    else if (f == "--csv") a.csv = val();
    else if (f == "--instances-csv") a.instances_csv = val();
    else if (f == "--shard") {
      const std::string v = val();
      const std::size_t slash = v.find('/');
      if (slash == std::string::npos) usage("--shard " + v + ": expected I/N");
      const double i = number(f, v.substr(0, slash), 0), n = number(f, v.substr(slash + 1), 1);
      if (i != std::floor(i) || n != std::floor(n) || n > 1e6) usage("--shard " + v + ": I and N must be integers (N <= 1e6)");
      a.shard = static_cast<int>(i);
      a.shards = static_cast<int>(n);
      if (a.shard >= a.shards) usage("--shard " + v + ": I must be below N");
    } else if (f == "--fold") {
      std::stringstream ss(val());
      for (std::string c; std::getline(ss, c, ',');) a.fold.push_back(c);
    }
    else usage("unknown argument " + f);
  }
  return a;
}

struct SeedLine {
  yards::YardClass cls;
  uint64_t base;
  int count;
};

std::vector<SeedLine> readSeeds(const std::string& path) {
  std::ifstream in(path);
  if (!in) usage("seeds file " + path + " cannot be read");
  std::vector<SeedLine> out;
  std::string line;
  for (int no = 1; std::getline(in, line); ++no) {
    if (const auto h = line.find('#'); h != std::string::npos) line.erase(h);
    std::stringstream ss(line);
    std::string name, extra;
    uint64_t base = 0;
    int count = 0;
    if (!(ss >> name)) continue;
    if (!(ss >> base >> count) || (ss >> extra) || count < 1) {
      usage(path + ":" + std::to_string(no) + ": expected 'class base_seed count' (count >= 1)");
    }
    try {
      out.push_back({yards::parseYardClass(name), base, count});
    } catch (const std::invalid_argument& e) {
      usage(path + ":" + std::to_string(no) + ": " + e.what());
    }
  }
  return out;
}

struct Run {
  PlanStatus status = PlanStatus::kNoPath;
  double time_s = 0, cost = 0;
  double cpu_s = 0;  // thread CPU time of the whole plan() call (robust to other processes' load)
  std::size_t expanded = 0;
  bool ran = false;
};

struct Row {
  std::string name;
  yards::YardClass cls = yards::YardClass::kRect5;
  uint64_t seed = 0;
  double occupied = 0;
  bool by_construction = false;
  double map_s = 0;
  Run ours, paper, ref;
};

Run planOnce(Planner& p, const runtime::OccupancyGrid& grid, const io::Scenario& sc) {
  p.prepareMap(grid);
  runtime::internal::Access::forgetGoalCache(p);
  const runtime::ContinuousState s{sc.start.x, sc.start.y, sc.start.heading, sc.start.steering};
  const runtime::ContinuousState g{sc.goal.x, sc.goal.y, sc.goal.heading, sc.goal.steering};
  timespec c0{}, c1{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
  const PlanResult r = p.plan(grid, s, g);
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
  Run run;
  run.cpu_s = static_cast<double>(c1.tv_sec - c0.tv_sec) + 1e-9 * static_cast<double>(c1.tv_nsec - c0.tv_nsec);
  run.ran = true;
  run.status = r.status;
  run.time_s = r.stats.time_s + r.heuristic_prepare_s;
  run.cost = r.cost;
  run.expanded = r.stats.expanded;
  return run;
}

/// Ours against the reference optimum: equal within 1e-6, or within [optimum, w x optimum] for w > 1.
bool costAgrees(double ours, double optimum, double w) {
  return ours >= optimum - 1e-6 && ours <= w * optimum + 1e-6;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

std::string fmt(double v, int digits = 1) {
  if (std::isnan(v)) return "n/a";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

PlannerOptions paperOptions(double limit_s, double max_exp) {
  PlannerOptions o;
  o.lazy_edges = false;
  o.informed.heading_bound = false;
  o.informed.obstacle_distance = false;
  o.informed.directions = 0;
  o.informed.lateral_offset_cells = 0;
  o.informed.goal_arrival = false;
  o.informed.heading_obstacle_nodes = 0;
  o.limits.max_time_s = limit_s;
  o.limits.max_expansions = static_cast<std::size_t>(max_exp);
  o.limits.max_states = 60'000'000;
  return o;
}

void writeOut(const std::string& path, const std::string& text) {
  if (path.empty()) return;
  const std::string tmp = path + ".tmp";
  {
    std::ofstream o(tmp);
    o << text;
    if (!o) throw std::runtime_error("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

/// One line per instance (the --instances-csv format that --fold reads back).
std::string instancesCsv(const std::vector<Row>& rows) {
  std::ostringstream inst;
  inst << "name,class,seed,occupied,map_ms,ours_status,ours_ms,ours_cpu_ms,ours_expanded,ours_cost,paper_status,"
          "paper_ms,paper_cpu_ms,paper_expanded,paper_cost,ref_status,ref_ms,ref_cost\n";
  for (const Row& r : rows) {
    auto st = [](const Run& x) { return x.ran ? runtime::toString(x.status) : "-"; };
    inst << r.name << "," << yards::toString(r.cls) << "," << r.seed << "," << fmt(r.occupied, 4) << ","
         << fmt(r.map_s * 1e3, 2) << "," << st(r.ours) << "," << fmt(r.ours.time_s * 1e3, 3) << ","
         << fmt(r.ours.cpu_s * 1e3, 3) << "," << r.ours.expanded << "," << fmt(r.ours.cost, 6) << "," << st(r.paper)
         << "," << fmt(r.paper.time_s * 1e3, 3) << "," << fmt(r.paper.cpu_s * 1e3, 3) << ","
         << r.paper.expanded << "," << fmt(r.paper.cost, 6) << "," << st(r.ref) << "," << fmt(r.ref.time_s * 1e3, 3)
         << "," << fmt(r.ref.cost, 6) << "\n";
  }
  return inst.str();
}

/// The rows of --instances-csv files; exits 2 naming the file and line on anything else. An instance in
/// two files is an error (shards must not overlap).
std::vector<Row> readInstances(const std::vector<std::string>& files) {
  std::vector<Row> rows;
  std::map<std::string, std::string> seen;  // instance name -> file
  const std::string header = instancesCsv({});
  for (const std::string& path : files) {
    std::ifstream in(path);
    if (!in) usage("--fold: " + path + " cannot be read");
    std::string line;
    if (!std::getline(in, line) || line + "\n" != header) usage("--fold: " + path + ": not a --instances-csv file (header)");
    for (int no = 2; std::getline(in, line); ++no) {
      const std::string where = "--fold: " + path + ":" + std::to_string(no) + ": ";
      std::vector<std::string> f;
      std::stringstream ss(line);
      for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
      if (f.size() != 18) usage(where + "expected 18 fields, found " + std::to_string(f.size()));
      auto num = [&](const std::string& v) {
        char* end = nullptr;
        const double d = std::strtod(v.c_str(), &end);
        if (v == "n/a") return std::nan("");
        if (v.empty() || *end || !std::isfinite(d)) usage(where + "'" + v + "' is not a number");
        return d;
      };
      auto run = [&](const std::string& status, Run& r) {
        if (status == "-") return;
        bool known = false;
        for (PlanStatus k : {PlanStatus::kFound, PlanStatus::kNoPath, PlanStatus::kInvalidStart,
                             PlanStatus::kInvalidGoal, PlanStatus::kLimitReached}) {
          if (status == runtime::toString(k)) r.status = k, known = true;
        }
        if (!known) usage(where + "unknown status '" + status + "'");
        r.ran = true;
      };
      Row r;
      r.name = f[0];
      try {
        r.cls = yards::parseYardClass(f[1]);
      } catch (const std::invalid_argument& e) {
        usage(where + e.what());
      }
      r.seed = static_cast<uint64_t>(std::strtoull(f[2].c_str(), nullptr, 10));
      r.occupied = num(f[3]);
      r.map_s = num(f[4]) / 1e3;
      run(f[5], r.ours);
      r.ours.time_s = num(f[6]) / 1e3, r.ours.cpu_s = num(f[7]) / 1e3;
      r.ours.expanded = static_cast<std::size_t>(num(f[8])), r.ours.cost = num(f[9]);
      run(f[10], r.paper);
      r.paper.time_s = num(f[11]) / 1e3, r.paper.cpu_s = num(f[12]) / 1e3;
      r.paper.expanded = static_cast<std::size_t>(num(f[13])), r.paper.cost = num(f[14]);
      run(f[15], r.ref);
      r.ref.time_s = num(f[16]) / 1e3, r.ref.cost = num(f[17]);
      if (!r.ours.ran) usage(where + "ours did not run");
      if (const auto it = seen.find(r.name); it != seen.end()) usage(where + r.name + " is also in " + it->second);
      seen[r.name] = path;
      rows.push_back(r);
    }
  }
  return rows;
}

/// The per-class table (Markdown into md, class,metric,value into csv) over `rows`, classes in `order`.
void summarise(const std::vector<Row>& rows, const std::vector<yards::YardClass>& order, double weight,
               std::ostringstream& md, std::ostringstream& csv) {
  const std::vector<std::string> head = {
      "class", "n", "found", "no_path", "other", "reachable found", "cpu median ms", "cpu p95 ms", "cpu max ms",
      "found > 50 ms", "found > 500 ms", "median exp", "p95 exp", "max exp", "no_path cpu max ms",
      "no_path > 1 s", "paper run", "paper found", "paper cpu median ms", "paper cpu p95 ms",
      "cpu ours/paper median", "cpu ours/paper p95", "exp ours/paper median", "checked", "agree",
      "wall median ms", "wall p95 ms", "wall max ms"};
  md << "|";
  for (const auto& h : head) md << " " << h << " |";
  md << "\n|";
  for (std::size_t i = 0; i < head.size(); ++i) md << "---|";
  md << "\n";
  csv << "class,metric,value\n";
  for (const yards::YardClass cls : order) {
    std::vector<double> t, tw, e, nt, ratio, eratio, pt;
    int n = 0, found = 0, nopath = 0, other = 0, reachable = 0, checked = 0, agree = 0, pfound = 0, prun = 0;
    for (const Row& r : rows) {
      if (r.cls != cls) continue;
      ++n;
      const bool reach = r.ours.status == PlanStatus::kFound || (r.paper.ran && r.paper.status == PlanStatus::kFound) ||
                         (r.ref.ran && r.ref.status == PlanStatus::kFound);
      reachable += reach;
      if (r.ours.status == PlanStatus::kFound) {
        ++found;
        t.push_back(r.ours.cpu_s * 1e3);
        tw.push_back(r.ours.time_s * 1e3);
        e.push_back(static_cast<double>(r.ours.expanded));
      } else if (r.ours.status == PlanStatus::kNoPath) {
        ++nopath;
        nt.push_back(r.ours.cpu_s * 1e3);
      } else {
        ++other;
      }
      prun += r.paper.ran;
      if (r.paper.ran && r.paper.status == PlanStatus::kFound) {
        ++pfound;
        pt.push_back(r.paper.cpu_s * 1e3);
        if (r.ours.status == PlanStatus::kFound) {
          ratio.push_back(r.ours.cpu_s / std::max(r.paper.cpu_s, 1e-9));
          eratio.push_back(static_cast<double>(std::max<std::size_t>(r.ours.expanded, 1)) /
                           static_cast<double>(std::max<std::size_t>(r.paper.expanded, 1)));
        }
      }
      if (r.ref.ran && (r.ref.status == PlanStatus::kFound || r.ref.status == PlanStatus::kNoPath)) {
        ++checked;
        agree += r.ref.status == r.ours.status &&
                 (r.ref.status != PlanStatus::kFound || costAgrees(r.ours.cost, r.ref.cost, weight));
      }
    }
    auto above = [](const std::vector<double>& v, double x) {
      return std::to_string(std::count_if(v.begin(), v.end(), [x](double d) { return d > x; }));
    };
    auto maxOf = [](const std::vector<double>& v) { return v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end()); };
    const std::string name = yards::toString(cls);
    const std::vector<std::string> cells = {
        name, std::to_string(n), std::to_string(found), std::to_string(nopath), std::to_string(other),
        std::to_string(found) + "/" + std::to_string(reachable), fmt(quantile(t, 0.5), 2), fmt(quantile(t, 0.95), 1),
        fmt(maxOf(t), 1), above(t, 50.0), above(t, 500.0), fmt(quantile(e, 0.5), 0), fmt(quantile(e, 0.95), 0),
        fmt(maxOf(e), 0), fmt(maxOf(nt), 1), above(nt, 1000.0), std::to_string(prun), std::to_string(pfound),
        fmt(quantile(pt, 0.5), 1), fmt(quantile(pt, 0.95), 1), fmt(quantile(ratio, 0.5), 3), fmt(quantile(ratio, 0.95), 3),
        fmt(quantile(eratio, 0.5), 4), std::to_string(checked), std::to_string(agree), fmt(quantile(tw, 0.5), 2),
        fmt(quantile(tw, 0.95), 1), fmt(maxOf(tw), 1)};
    md << "|";
    for (const auto& c : cells) md << " " << c << " |";
    md << "\n";
    for (std::size_t i = 1; i < head.size(); ++i) csv << name << "," << head[i] << "," << cells[i] << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  if (!args.fold.empty()) {  // summarise earlier runs' instance lines, plan nothing
    const std::vector<Row> rows = readInstances(args.fold);
    std::vector<yards::YardClass> order;
    for (const yards::YardClass c : yards::allYardClasses()) {
      if (std::any_of(rows.begin(), rows.end(), [c](const Row& r) { return r.cls == c; })) order.push_back(c);
    }
    std::ostringstream md, csv;
    summarise(rows, order, args.weight, md, csv);
    int disagreements = 0;
    for (const Row& r : rows) {
      const bool decided = r.ref.ran && (r.ref.status == PlanStatus::kFound || r.ref.status == PlanStatus::kNoPath);
      disagreements += decided && (r.ref.status != r.ours.status ||
                                   (r.ref.status == PlanStatus::kFound && !costAgrees(r.ours.cost, r.ref.cost, args.weight)));
    }
    md << "\nFolded from " << args.fold.size() << " instance files (" << rows.size()
       << " instances; limits as in each run's own table). Disagreements with the reference: " << disagreements << ".\n";
    std::cout << md.str();
    writeOut(args.md, md.str());
    writeOut(args.csv, csv.str());
    writeOut(args.instances_csv, instancesCsv(rows));
    return disagreements == 0 ? 0 : 1;
  }
  std::vector<SeedLine> seeds = readSeeds(args.seeds);
  if (!args.classes.empty()) {
    std::vector<SeedLine> keep;
    for (const std::string& c : args.classes) {
      yards::YardClass k;
      try {
        k = yards::parseYardClass(c);
      } catch (const std::invalid_argument& e) {
        usage(std::string("--classes: ") + e.what());
      }
      bool found = false;
      for (const SeedLine& s : seeds) if (s.cls == k) keep.push_back(s), found = true;
      if (!found) usage("--classes: " + c + " has no line in " + args.seeds);
    }
    seeds = keep;
  }
  if (!std::filesystem::exists(args.library)) usage("library " + args.library + " not found (--library or G2T_LIBRARY)");
  const schema::Library lib = runtime::loadLibrary(args.library);
  const auto t_con = std::chrono::steady_clock::now();
  PlannerOptions ours_opt;
  ours_opt.suboptimality_bound = args.weight;
  ours_opt.informed.heading_obstacle_after = static_cast<std::size_t>(args.heading_after);
  ours_opt.informed.heading_obstacle_nodes = static_cast<std::size_t>(args.heading_nodes);
  ours_opt.limits.max_time_s = args.our_limit_s;
  if (args.our_max_exp > 0) ours_opt.limits.max_expansions = static_cast<std::size_t>(args.our_max_exp);
  Planner ours(lib, ours_opt);
  const double construct_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_con).count();
  Planner paper(lib, paperOptions(args.paper_limit_s, args.paper_max_exp));
  Planner reference(lib, paperOptions(args.check_limit_s, args.check_max_exp));

  yards::YardOptions yopt;
  if (std::abs(ours.context().checkerResolution() - yopt.resolution_m) > 1e-12) {
    std::cerr << "bench_yards: the generator's map resolution " << yopt.resolution_m
              << " m must equal the context's checker resolution " << ours.context().checkerResolution() << " m\n";
    return 1;
  }
  const yards::YardGenerator gen(runtime::internal::Access::primitives(ours),
                                 runtime::internal::Access::footprints(ours.context()), yopt);

  std::filesystem::path dir = args.files;
  const bool temp_dir = dir.empty();
  if (temp_dir) {
    dir = std::filesystem::temp_directory_path() / ("g2t_yards_" + std::to_string(::getpid()));
  }
  std::vector<Row> rows;
  int disagreements = 0;
  for (const SeedLine& sl : seeds) {
    const int n = args.count > 0 ? args.count : sl.count;
    for (int i = 0; i < n; ++i) {
      if (i % args.shards != args.shard) continue;
      const uint64_t seed = yards::instanceSeed(sl.base, i);
      const yards::YardInstance y = gen.make(sl.cls, seed);
      const std::string sc_path = yards::writeYard(y, dir.string());
      if (args.generate_only) continue;
      const io::Scenario sc = io::loadScenario(sc_path);
      const runtime::OccupancyGrid grid = io::loadMap(sc.map_path);
      if (grid.contentHash() != y.grid.contentHash()) {
        std::cerr << "bench_yards: " << sc.map_path << " does not load back to the generated map\n";
        return 1;
      }
      Row row;
      row.name = y.name;
      row.cls = y.cls;
      row.seed = seed;
      row.occupied = y.occupied_fraction;
      row.by_construction = y.unreachable_by_construction;
      const auto t_map = std::chrono::steady_clock::now();
      ours.prepareMap(grid);
      row.map_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_map).count();
      row.ours = planOnce(ours, grid, sc);
      if (args.paper_every > 0 && i % args.paper_every == 0) row.paper = planOnce(paper, grid, sc);
      if (args.check_every > 0 && i % args.check_every == 0) {
        row.ref = planOnce(reference, grid, sc);
        const bool decided = row.ref.status == PlanStatus::kFound || row.ref.status == PlanStatus::kNoPath;
        if (decided && (row.ref.status != row.ours.status ||
                        (row.ref.status == PlanStatus::kFound && !costAgrees(row.ours.cost, row.ref.cost, args.weight)))) {
          ++disagreements;
          std::cerr << "bench_yards: " << y.name << ": ours " << runtime::toString(row.ours.status) << " cost "
                    << row.ours.cost << ", reference " << runtime::toString(row.ref.status) << " cost "
                    << row.ref.cost << "\n";
        }
      }
      std::fprintf(stderr, "%-24s ours %-13s %8.1f ms cpu %7zu exp | paper %-13s %8.1f ms cpu %8zu exp%s\n",
                   y.name.c_str(), runtime::toString(row.ours.status), row.ours.cpu_s * 1e3, row.ours.expanded,
                   row.paper.ran ? runtime::toString(row.paper.status) : "-", row.paper.cpu_s * 1e3,
                   row.paper.expanded,
                   row.ref.ran ? (std::string(" | ref ") + runtime::toString(row.ref.status) + " " +
                                  fmt(row.ref.time_s * 1e3) + " ms").c_str()
                               : "");
      rows.push_back(row);
    }
  }
  if (temp_dir) std::filesystem::remove_all(dir);
  if (args.generate_only) {
    std::cout << "bench_yards: wrote the instances to " << dir.string() << "\n";
    return 0;
  }

  // ---- per-class summary ----
  std::vector<yards::YardClass> order;
  for (const SeedLine& sl : seeds) order.push_back(sl.cls);
  std::ostringstream md, csv;
  summarise(rows, order, args.weight, md, csv);
  md << "\nPlanning time: cpu = thread CPU time of plan() (snapping, per-goal heuristic preparation, search, "
        "path), wall = the search's clock (search + per-goal preparation); the per-map checker, field masks and "
        "eroded map are apart (median per map, wall: "
     << fmt(quantile([&] { std::vector<double> v; for (const Row& r : rows) v.push_back(r.map_s * 1e3); return v; }(), 0.5), 1)
     << " ms). Planner construction " << fmt(construct_s * 1e3, 0) << " ms. Ours limit " << args.our_limit_s
     << " s" << (args.our_max_exp > 0 ? ", " + fmt(args.our_max_exp, 0) + " expansions" : std::string())
     << ". Paper's method limits " << args.paper_max_exp << " expansions / " << args.paper_limit_s
     << " s, reference limits " << args.check_max_exp << " expansions / " << args.check_limit_s << " s. Ours with suboptimality bound " << args.weight
     << ", heading-aware bound after " << args.heading_after << " expansions, " << args.heading_nodes << " nodes"
     << (args.shards > 1 ? ". Shard " + std::to_string(args.shard) + "/" + std::to_string(args.shards) : std::string())
     << ". Disagreements with the reference: " << disagreements
     << ".\n";
  std::cout << md.str();
  writeOut(args.md, md.str());
  writeOut(args.csv, csv.str());
  writeOut(args.instances_csv, instancesCsv(rows));
  return disagreements == 0 ? 0 : 1;
}
