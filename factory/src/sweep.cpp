// Sweeps: many libraries from one base config, catalogued in index.csv / index.json. See sweep.hpp.
#include "g2t/factory/sweep.hpp"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>

#include "g2t/factory/build.hpp"
#include "g2t/factory/library_check.hpp"
#include "g2t/factory/provenance.hpp"
#include "g2t/factory/targets.hpp"
#include "g2t/factory/text_file.hpp"
#include "g2t/factory/worker_pool.hpp"
#include "g2t/schema/library_io.hpp"

namespace g2t::factory {
namespace {
namespace fs = std::filesystem;

// estimatePointWork() calibration on configs/paper.yaml (units of 10 us of one core): the solve, 381 OCPs
// x 40 intervals, takes ~29 CPU s, so ~190 units per interval; the heuristic table, 4.9 M entries x ~115
// primitives per start, ~5 CPU s with the paper's 120 m cap (~25 with 200 m), so ~1250 entry-motions per
// unit. (The table's cost grows steeply with the cap, which this estimate ignores: it only balances shards.)
constexpr long long kSolveUnitsPerInterval = 190;
constexpr long long kTableEntryMotionsPerUnit = 1250;

std::string flow(const YAML::Node& n) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::Flow << n;
  return e.c_str();
}

std::string absolute(const std::string& rel, const std::string& relative_to_file) {
  fs::path p = rel;
  if (p.is_relative()) p = fs::path(relative_to_file).parent_path() / p;
  return fs::weakly_canonical(p).string();
}

/// The config of one point: the base file's YAML with the point's overrides, parsed and validated.
FactoryConfig pointConfig(const SweepSpec& spec, const SweepPoint& p) {
  YAML::Node root;
  try {
    root = YAML::Load(readTextFile(spec.base_path, "base config"));
  } catch (const YAML::Exception& e) {
    throw ConfigError(spec.base_path, "", std::string("not valid YAML: ") + e.what());
  }
  if (!p.vehicle_path.empty()) root["vehicle"] = p.vehicle_path;
  if (p.headings > 0) root["lattice"]["headings"] = p.headings;
  if (!p.equilibria_yaml.empty()) root["lattice"]["equilibria"] = YAML::Load(p.equilibria_yaml);
  if (!p.heading_changes_yaml.empty()) root["primitives"]["heading_changes"] = YAML::Load(p.heading_changes_yaml);
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << root;
  return parseConfig(e.c_str(), spec.base_path);
}

std::string csvField(std::string s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

nlohmann::json entryJson(const SweepEntry& e) {
  return {{"point", e.point.index}, {"label", e.point.label}, {"status", e.status}, {"reason", e.reason},
          {"file", e.file}, {"config_sha256", e.config_sha256}, {"vehicle", e.vehicle},
          {"geometry", {{"L1", e.L1}, {"L2", e.L2}, {"L3", e.L3}, {"M1", e.M1}}}, {"headings", e.headings},
          {"alpha_e", e.alpha_e}, {"ocps", e.ocps}, {"solved", e.solved}, {"failed", e.failed},
          {"primitives", e.primitives}, {"primitives_reduced", e.primitives_reduced}, {"build_time_s", e.build_time_s}};
}

SweepEntry entryFromJson(const nlohmann::json& j) {
  SweepEntry e;
  e.point.index = j.at("point").get<int>();
  e.point.label = j.at("label").get<std::string>();
  e.status = j.at("status").get<std::string>();
  e.reason = j.at("reason").get<std::string>();
  e.file = j.at("file").get<std::string>();
  e.config_sha256 = j.at("config_sha256").get<std::string>();
  e.vehicle = j.at("vehicle").get<std::string>();
  const auto& g = j.at("geometry");
  e.L1 = g.at("L1").get<double>();
  e.L2 = g.at("L2").get<double>();
  e.L3 = g.at("L3").get<double>();
  e.M1 = g.at("M1").get<double>();
  e.headings = j.at("headings").get<int>();
  e.alpha_e = j.at("alpha_e").get<std::vector<double>>();
  e.ocps = j.at("ocps").get<long long>();
  e.solved = j.at("solved").get<long long>();
  e.failed = j.at("failed").get<long long>();
  e.primitives = j.at("primitives").get<long long>();
  e.primitives_reduced = j.at("primitives_reduced").get<long long>();
  e.build_time_s = j.at("build_time_s").get<double>();
  return e;
}

void writeIndex(const std::vector<SweepEntry>& entries, const std::string& dir) {
  std::ostringstream csv;
  csv.precision(10);
  csv << "point,label,status,reason,file,config_sha256,vehicle,L1,L2,L3,M1,headings,alpha_e,ocps,solved,failed,primitives,"
         "primitives_reduced,build_time_s\n";
  nlohmann::json js = nlohmann::json::array();
  for (const SweepEntry& e : entries) {
    std::ostringstream alphas;
    alphas.precision(10);
    for (std::size_t i = 0; i < e.alpha_e.size(); ++i) alphas << (i ? " " : "") << e.alpha_e[i];
    csv << e.point.index << "," << csvField(e.point.label) << "," << e.status << "," << csvField(e.reason) << "," << e.file << ","
        << e.config_sha256 << "," << csvField(e.vehicle) << "," << e.L1 << "," << e.L2 << "," << e.L3 << "," << e.M1 << ","
        << e.headings << "," << alphas.str() << "," << e.ocps << "," << e.solved << "," << e.failed << "," << e.primitives << ","
        << e.primitives_reduced << "," << e.build_time_s << "\n";
    js.push_back(entryJson(e));
  }
  writeTextFileAtomically((fs::path(dir) / "index.csv").string(), csv.str());
  writeTextFileAtomically((fs::path(dir) / "index.json").string(), js.dump(2) + "\n");
}

constexpr const char* kPartialFormat = "g2t-sweep-partial-index-1";
constexpr const char* kPartialDir = "index.d";

std::string partialName(int shard, int shards) {
  return "shard-" + std::to_string(shard) + "-of-" + std::to_string(shards) + ".json";
}

void fillCounts(SweepEntry& e, const schema::Library& lib) {
  e.ocps = static_cast<long long>(lib.ocps.size());
  e.solved = lib.provenance.solved;
  e.failed = lib.provenance.failed + lib.provenance.rejected;
  e.primitives = static_cast<long long>(lib.primitives.size());
  e.primitives_reduced = 0;
  for (const auto& p : lib.primitives) e.primitives_reduced += p.reduced_away ? 0 : 1;
}

/// A sweep's points resolved: the entries (config hash, file name, geometry; "failed" for configs that do
/// not resolve, "duplicate" for a config equal to an earlier point's) and the configs.
struct Resolved {
  std::vector<SweepEntry> entries;
  std::vector<FactoryConfig> configs;
  std::vector<int> first_of;  ///< per point: the first point with the same config (itself if first; -1 failed)
};

Resolved resolvePoints(const SweepSpec& spec) {
  Resolved r;
  r.entries.resize(spec.points.size());
  r.configs.resize(spec.points.size());
  r.first_of.assign(spec.points.size(), -1);
  std::map<std::string, int> first_with_hash;
  for (std::size_t i = 0; i < spec.points.size(); ++i) {
    SweepEntry& e = r.entries[i];
    e.point = spec.points[i];
    try {
      r.configs[i] = pointConfig(spec, e.point);
    } catch (const ConfigError& err) {
      e.status = "failed";
      e.reason = err.what();
      continue;
    }
    const FactoryConfig& c = r.configs[i];
    e.config_sha256 = sha256Hex(resolvedYaml(c));
    e.file = spec.name + "-" + e.config_sha256.substr(0, 16) + ".h5";
    e.vehicle = c.vehicle.name;
    e.L1 = c.vehicle.geometry.L1;
    e.L2 = c.vehicle.geometry.L2;
    e.L3 = c.vehicle.geometry.L3;
    e.M1 = c.vehicle.geometry.M1;
    e.headings = c.lattice.headings;
    e.alpha_e = c.lattice.alpha_e;
    const auto [it, fresh] = first_with_hash.emplace(e.config_sha256, static_cast<int>(i));
    r.first_of[i] = it->second;
    if (!fresh) {
      e.status = "duplicate";
      e.reason = "same config as point " + std::to_string(it->second);
    }
  }
  return r;
}

/// What identifies a sweep across machines: its name and every point's label and config hash (or error).
std::string sweepDigest(const SweepSpec& spec, const Resolved& r) {
  std::ostringstream os;
  os << spec.name << "\n";
  for (const SweepEntry& e : r.entries) os << e.point.index << "\t" << e.point.label << "\t" << e.config_sha256 << "\n";
  return sha256Hex(os.str());
}

ShardPlan assign(const Resolved& r, int shards) {
  // Groups: the points sharing a config go together (only the first builds); unresolved points alone.
  struct Group {
    long long work = 0;
    int first = 0;
    std::vector<int> members;
  };
  std::map<int, Group> groups;
  for (std::size_t i = 0; i < r.entries.size(); ++i) {
    const int key = r.first_of[i] >= 0 ? r.first_of[i] : static_cast<int>(i);
    Group& g = groups[key];
    if (g.members.empty()) {
      g.first = key;
      g.work = r.first_of[i] >= 0 ? estimatePointWork(r.configs[i]) : 0;
    }
    g.members.push_back(static_cast<int>(i));
  }
  std::vector<const Group*> order;
  for (const auto& [k, g] : groups) order.push_back(&g);
  std::stable_sort(order.begin(), order.end(), [](const Group* a, const Group* b) {
    return a->work != b->work ? a->work > b->work : a->first < b->first;
  });
  std::vector<long long> load(static_cast<std::size_t>(shards), 0);
  ShardPlan plan;
  plan.shard_of.assign(r.entries.size(), 0);
  plan.work.assign(r.entries.size(), 0);
  for (const Group* g : order) {
    const int s = static_cast<int>(std::min_element(load.begin(), load.end()) - load.begin());  // lowest index on ties
    load[static_cast<std::size_t>(s)] += g->work;
    for (int m : g->members) plan.shard_of[static_cast<std::size_t>(m)] = s;
    plan.work[static_cast<std::size_t>(g->first)] = g->work;
  }
  return plan;
}

/// The cache check: true when `path` is a readable library built from config hash e.config_sha256 (then
/// e's counts are filled from it).
bool usableCachedLibrary(const std::string& path, SweepEntry& e, const std::function<void(const std::string&)>& log) {
  if (!fs::exists(path)) return false;
  try {
    // Trusted only after the full independent check (`lattice-factory verify`): damaged trajectories
    // would otherwise be kept as cached.
    schema::Library lib;
    const LibraryCheckReport check = checkLibraryFile(path, {}, &lib);
    if (!check.ok()) throw std::runtime_error("verify: " + check.failures.front());
    if (lib.provenance.config_sha256 != e.config_sha256) {
      log("point " + std::to_string(e.point.index) + ": existing " + e.file + " has config hash " +
          lib.provenance.config_sha256 + ", not its name's; rebuilding");
      return false;
    }
    fillCounts(e, lib);
    return true;
  } catch (const std::exception& err) {
    log("point " + std::to_string(e.point.index) + ": existing " + e.file + " is not a usable library (" + err.what() +
        "); rebuilding");
    return false;
  }
}

}  // namespace

SweepSpec loadSweep(const std::string& path) {
  const std::string text = readTextFile(path, "sweep");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path, "", std::string("not valid YAML: ") + e.what());
  }
  if (!root.IsMap()) throw ConfigError(path, "", "the file must hold a YAML mapping");
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (k != "name" && k != "base" && k != "vehicles" && k != "headings" && k != "equilibria" && k != "points") {
      throw ConfigError(path, k, "unknown key (allowed: name, base, vehicles, headings, equilibria, points)");
    }
  }
  SweepSpec s;
  s.source_path = path;
  s.name = root["name"] ? root["name"].as<std::string>() : fs::path(path).stem().string();
  if (!root["base"] || !root["base"].IsScalar()) throw ConfigError(path, "base", "is required: the base config file");
  s.base_path = absolute(root["base"].Scalar(), path);
  if (!fs::exists(s.base_path)) throw ConfigError(path, "base", "no such file: " + s.base_path);

  auto list = [&](const char* key) {
    const YAML::Node n = root[key];
    if (n && !n.IsSequence()) throw ConfigError(path, key, "must be a list");
    if (n && n.size() == 0) throw ConfigError(path, key, "is empty");
    return n;
  };
  auto headingCount = [&](const YAML::Node& n, const std::string& key) {
    try {
      return n.as<int>();
    } catch (const YAML::Exception&) {
      throw ConfigError(path, key, "must be an integer heading count, got '" + flow(n) + "'");
    }
  };
  // A heading entry: a count, or {count: N, heading_changes: [...]} (the changes are in steps of that set).
  auto headingsOf = [&](const YAML::Node& n, const std::string& key, SweepPoint& p) {
    if (n.IsMap()) {
      for (const auto& kv : n) {
        const std::string k = kv.first.as<std::string>();
        if (k != "count" && k != "heading_changes") throw ConfigError(path, key + "." + k, "unknown key (allowed: count, heading_changes)");
      }
      if (!n["count"]) throw ConfigError(path, key + ".count", "is required");
      p.headings = headingCount(n["count"], key + ".count");
      if (n["heading_changes"]) {
        if (!n["heading_changes"].IsSequence()) throw ConfigError(path, key + ".heading_changes", "must be a list of steps");
        p.heading_changes_yaml = flow(n["heading_changes"]);
      }
    } else {
      p.headings = headingCount(n, key);
    }
  };
  auto equilibriaOf = [&](const YAML::Node& n, const std::string& key) {
    if (!n.IsMap()) throw ConfigError(path, key, "must be a mapping like {alpha_e: [...]} or {trailer_radii_m: [...]}");
    return flow(n);
  };
  const YAML::Node vs = list("vehicles"), hs = list("headings"), es = list("equilibria"), ps = list("points");
  if (vs || hs || es) {
    const std::size_t nv = vs ? vs.size() : 1, nh = hs ? hs.size() : 1, ne = es ? es.size() : 1;
    for (std::size_t iv = 0; iv < nv; ++iv) {
      for (std::size_t ih = 0; ih < nh; ++ih) {
        for (std::size_t ie = 0; ie < ne; ++ie) {
          SweepPoint p;
          if (vs) p.vehicle_path = absolute(vs[iv].as<std::string>(), path);
          if (hs) headingsOf(hs[ih], "headings[" + std::to_string(ih) + "]", p);
          if (es) p.equilibria_yaml = equilibriaOf(es[ie], "equilibria[" + std::to_string(ie) + "]");
          s.points.push_back(p);
        }
      }
    }
  }
  if (ps) {
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const std::string key = "points[" + std::to_string(i) + "]";
      const YAML::Node n = ps[i];
      if (!n.IsMap()) throw ConfigError(path, key, "must be a mapping with vehicle, headings and/or equilibria");
      SweepPoint p;
      for (const auto& kv : n) {
        const std::string k = kv.first.as<std::string>();
        if (k == "vehicle") {
          p.vehicle_path = absolute(kv.second.as<std::string>(), path);
        } else if (k == "headings") {
          headingsOf(kv.second, key + ".headings", p);
        } else if (k == "equilibria") {
          p.equilibria_yaml = equilibriaOf(kv.second, key + ".equilibria");
        } else {
          throw ConfigError(path, key + "." + k, "unknown key (allowed: vehicle, headings, equilibria)");
        }
      }
      s.points.push_back(p);
    }
  }
  if (s.points.empty()) throw ConfigError(path, "", "no points: give vehicles/headings/equilibria axes or points");
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    SweepPoint& p = s.points[i];
    p.index = static_cast<int>(i);
    p.label = "vehicle=" + (p.vehicle_path.empty() ? std::string("base") : fs::path(p.vehicle_path).stem().string()) +
              " headings=" + (p.headings ? std::to_string(p.headings) : std::string("base")) +
              (p.heading_changes_yaml.empty() ? std::string() : " heading_changes=" + p.heading_changes_yaml) +
              " equilibria=" + (p.equilibria_yaml.empty() ? std::string("base") : p.equilibria_yaml);
  }
  return s;
}

std::pair<int, int> parseShard(const std::string& text) {
  const auto slash = text.find('/');
  auto number = [&](const std::string& part) {
    if (part.empty() || part.size() > 6 || part.find_first_not_of("0123456789") != std::string::npos) {
      throw std::invalid_argument("--shard '" + text + "': expected K/N with integers 0 <= K < N");
    }
    return std::stoi(part);
  };
  if (slash == std::string::npos) throw std::invalid_argument("--shard '" + text + "': expected K/N, e.g. 0/3");
  const int k = number(text.substr(0, slash)), n = number(text.substr(slash + 1));
  if (n < 1 || k >= n) throw std::invalid_argument("--shard '" + text + "': need 0 <= K < N and N >= 1");
  return {k, n};
}

long long estimatePointWork(const FactoryConfig& config) {
  const schema::LatticeInfo lattice = makeLattice(config);
  const ForwardPlan plan = planForward(config, lattice);
  const long long solve = static_cast<long long>(plan.ocps.size()) * config.solver.intervals * kSolveUnitsPerInterval;
  long long table = 0;
  const long long R = static_cast<long long>(std::floor(config.reduction.heuristic_radius_m / config.lattice.resolution_m + 1e-9));
  if (R > 0) {
    const long long HA = static_cast<long long>(lattice.headingCount()) * lattice.alphaCount();
    const long long per_start = 2 * static_cast<long long>(plan.primitives.size()) / std::max(1LL, HA);
    const long long slabs = static_cast<long long>(canonicalStarts(lattice).size());
    table = slabs * HA * (2 * R + 1) * (2 * R + 1) * per_start / kTableEntryMotionsPerUnit;
  }
  return solve + table;
}

ShardPlan shardAssignment(const SweepSpec& spec, int shards) {
  if (shards < 1) throw std::invalid_argument("sweep: the shard count must be >= 1");
  return assign(resolvePoints(spec), shards);
}

std::vector<SweepEntry> runSweep(const SweepSpec& spec, const std::string& out_dir, const SweepOptions& options) {
  if (options.shards < 1 || options.shard < 0 || options.shard >= options.shards) {
    throw std::invalid_argument("sweep: shard " + std::to_string(options.shard) + " of " + std::to_string(options.shards) +
                                " does not exist");
  }
  fs::create_directories(out_dir);
  std::mutex log_mutex;
  const std::function<void(const std::string&)> log = [&](const std::string& line) {
    if (!options.verbose) return;
    std::lock_guard<std::mutex> lock(log_mutex);
    std::fprintf(stderr, "%s\n", line.c_str());
  };
  Resolved r = resolvePoints(spec);
  const std::vector<int> shard_of = assign(r, options.shards).shard_of;
  std::vector<int> mine, to_build;
  for (std::size_t i = 0; i < r.entries.size(); ++i) {
    if (shard_of[i] != options.shard) continue;
    mine.push_back(static_cast<int>(i));
    SweepEntry& e = r.entries[i];
    if (!e.status.empty()) {  // failed to resolve, or a duplicate (its first point is in this shard too)
      if (e.status == "failed") log("point " + std::to_string(i) + " (" + e.point.label + "): failed: " + e.reason);
      continue;
    }
    if (usableCachedLibrary((fs::path(out_dir) / e.file).string(), e, log)) {
      e.status = "cached";
      log("point " + std::to_string(i) + " (" + e.point.label + "): cached " + e.file);
      continue;
    }
    to_build.push_back(static_cast<int>(i));
  }

  if (!to_build.empty()) {
    WorkerPool pool(options.worker_executable.empty() ? WorkerPool::selfExecutable() : options.worker_executable,
                    options.workers);
    tbb::task_arena arena(options.workers);
    arena.execute([&] {
      tbb::parallel_for(0, static_cast<int>(to_build.size()), [&](int k) {
        const int i = to_build[k];
        SweepEntry& e = r.entries[i];
        BuildOptions bo;
        bo.workers = options.workers;
        bo.pool = &pool;
        try {
          BuildReport report;
          const schema::Library lib = buildLibrary(r.configs[i], bo, &report);
          schema::writeLibrary(lib, (fs::path(out_dir) / e.file).string());
          e.status = "built";
          e.build_time_s = report.wall_time_s;
          fillCounts(e, lib);
          log("point " + std::to_string(i) + " (" + e.point.label + "): built " + e.file + ", " +
              std::to_string(e.primitives) + " primitives, " + std::to_string(e.failed) + " failed OCPs");
        } catch (const std::exception& err) {
          e.status = "failed";
          e.reason = err.what();
          log("point " + std::to_string(i) + " (" + e.point.label + "): failed: " + e.reason);
        }
      });
    });
  }
  // Duplicates take their first point's counts (same library file).
  for (int i : mine) {
    SweepEntry& e = r.entries[static_cast<std::size_t>(i)];
    if (e.status != "duplicate") continue;
    const SweepEntry& first = r.entries[static_cast<std::size_t>(r.first_of[static_cast<std::size_t>(i)])];
    if (first.status == "failed") {
      e.status = "failed";
      e.reason = "same config as point " + std::to_string(first.point.index) + ", which failed: " + first.reason;
    }
  }
  std::vector<SweepEntry> out;
  for (int i : mine) out.push_back(r.entries[static_cast<std::size_t>(i)]);
  if (options.shards == 1) {
    writeIndex(out, out_dir);
  } else {
    nlohmann::json rows = nlohmann::json::array();
    for (const SweepEntry& e : out) rows.push_back(entryJson(e));
    const nlohmann::json partial = {{"format", kPartialFormat},     {"sweep", spec.name},
                                    {"sweep_digest", sweepDigest(spec, r)}, {"points", spec.points.size()},
                                    {"shard", options.shard},        {"shards", options.shards},
                                    {"rows", rows}};
    fs::create_directories(fs::path(out_dir) / kPartialDir);
    writeTextFileAtomically((fs::path(out_dir) / kPartialDir / partialName(options.shard, options.shards)).string(),
                            partial.dump(2) + "\n");
  }
  return out;
}

std::vector<SweepEntry> mergeSweepIndex(const std::string& dir) {
  const fs::path pdir = fs::path(dir) / kPartialDir;
  std::vector<fs::path> files;
  if (fs::is_directory(pdir)) {
    for (const auto& de : fs::directory_iterator(pdir)) {
      const std::string n = de.path().filename().string();
      if (de.is_regular_file() && n.size() > 5 && n.compare(n.size() - 5, 5, ".json") == 0) files.push_back(de.path());
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::runtime_error("index: no partial indexes in " + pdir.string() + " (run the shards first)");
  std::string digest, name, digest_file;
  long long points = -1;
  std::map<int, std::pair<SweepEntry, std::string>> rows;  // point -> row, partial file it came from
  for (const fs::path& f : files) {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(readTextFile(f.string(), "partial index"));
      if (j.at("format").get<std::string>() != kPartialFormat) throw std::runtime_error("unknown format");
    } catch (const std::exception& err) {
      throw std::runtime_error("index: " + f.string() + " is not a partial sweep index: " + err.what());
    }
    const std::string d = j.at("sweep_digest").get<std::string>();
    if (digest.empty()) {
      digest = d;
      digest_file = f.filename().string();
      name = j.at("sweep").get<std::string>();
      points = j.at("points").get<long long>();
    } else if (d != digest) {
      throw std::runtime_error("index: " + f.filename().string() + " and " + digest_file + " in " + pdir.string() +
                               " come from different sweeps (or a changed sweep file); remove the stale one");
    }
    for (const auto& row : j.at("rows")) {
      SweepEntry e;
      try {
        e = entryFromJson(row);
      } catch (const std::exception& err) {
        throw std::runtime_error("index: " + f.string() + ": a row is malformed: " + err.what());
      }
      if (e.point.index < 0 || e.point.index >= points) {
        throw std::runtime_error("index: " + f.string() + ": point " + std::to_string(e.point.index) + " is not a point of the " +
                                 std::to_string(points) + "-point sweep");
      }
      const auto [it, fresh] = rows.emplace(e.point.index, std::make_pair(e, f.filename().string()));
      if (!fresh) {
        throw std::runtime_error("index: point " + std::to_string(e.point.index) + " (" + e.point.label + ") is present twice: in " +
                                 it->second.second + " and in " + f.filename().string() +
                                 " (partial indexes of different shard counts? remove the stale ones)");
      }
    }
  }
  std::vector<std::string> missing;
  for (long long p = 0; p < points; ++p) {
    if (!rows.count(static_cast<int>(p))) missing.push_back(std::to_string(p));
  }
  if (!missing.empty()) {
    std::string list;
    for (std::size_t i = 0; i < missing.size() && i < 20; ++i) list += (i ? ", " : "") + missing[i];
    if (missing.size() > 20) list += ", ...";
    std::string have;
    for (const fs::path& f : files) have += (have.empty() ? "" : ", ") + f.filename().string();
    throw std::runtime_error("index: " + std::to_string(missing.size()) + " of " + std::to_string(points) + " points missing (" +
                             list + "); partial indexes found: " + have + " - has every shard finished?");
  }
  std::vector<SweepEntry> out;
  for (auto& [p, row] : rows) {
    SweepEntry& e = row.first;
    if (e.status == "built" || e.status == "cached" || e.status == "duplicate") {
      const std::string want = name + "-" + e.config_sha256.substr(0, std::min<std::size_t>(16, e.config_sha256.size())) + ".h5";
      if (e.config_sha256.size() != 64 || e.file != want) {
        throw std::runtime_error("index: point " + std::to_string(p) + ": file name " + e.file + " is not its config hash's (" +
                                 want + ")");
      }
      const fs::path lib_path = fs::path(dir) / e.file;
      std::string hash;
      try {
        schema::ReadOptions ro;
        ro.load_trajectories = false;
        ro.load_heuristic = false;
        ro.load_ocps = false;
        hash = schema::readLibrary(lib_path.string(), ro).provenance.config_sha256;
      } catch (const std::exception& err) {
        throw std::runtime_error("index: point " + std::to_string(p) + " (" + e.point.label + "): library " + lib_path.string() +
                                 " is missing or unreadable: " + err.what());
      }
      if (hash != e.config_sha256) {
        throw std::runtime_error("index: point " + std::to_string(p) + ": library " + lib_path.string() +
                                 " does not match its content name: it was built from config hash " + hash);
      }
    }
    out.push_back(e);
  }
  writeIndex(out, dir);
  return out;
}

}  // namespace g2t::factory
