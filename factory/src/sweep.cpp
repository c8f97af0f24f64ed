// Sweeps: many libraries from one base config, catalogued in index.csv / index.json. See sweep.hpp.
#include "g2t/factory/sweep.hpp"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>

#include "g2t/factory/build.hpp"
#include "g2t/factory/library_check.hpp"
#include "g2t/factory/provenance.hpp"
#include "g2t/factory/text_file.hpp"
#include "g2t/factory/worker_pool.hpp"
#include "g2t/schema/library_io.hpp"

namespace g2t::factory {
namespace {
namespace fs = std::filesystem;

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
    js.push_back({{"point", e.point.index}, {"label", e.point.label}, {"status", e.status}, {"reason", e.reason},
                  {"file", e.file}, {"config_sha256", e.config_sha256}, {"vehicle", e.vehicle},
                  {"geometry", {{"L1", e.L1}, {"L2", e.L2}, {"L3", e.L3}, {"M1", e.M1}}}, {"headings", e.headings},
                  {"alpha_e", e.alpha_e}, {"ocps", e.ocps}, {"solved", e.solved}, {"failed", e.failed},
                  {"primitives", e.primitives}, {"primitives_reduced", e.primitives_reduced}, {"build_time_s", e.build_time_s}});
  }
  writeTextFileAtomically((fs::path(dir) / "index.csv").string(), csv.str());
  writeTextFileAtomically((fs::path(dir) / "index.json").string(), js.dump(2) + "\n");
}

void fillCounts(SweepEntry& e, const schema::Library& lib) {
  e.ocps = static_cast<long long>(lib.ocps.size());
  e.solved = lib.provenance.solved;
  e.failed = lib.provenance.failed + lib.provenance.rejected;
  e.primitives = static_cast<long long>(lib.primitives.size());
  e.primitives_reduced = 0;
  for (const auto& p : lib.primitives) e.primitives_reduced += p.reduced_away ? 0 : 1;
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

std::vector<SweepEntry> runSweep(const SweepSpec& spec, const std::string& out_dir, const SweepOptions& options) {
  fs::create_directories(out_dir);
  std::vector<SweepEntry> entries(spec.points.size());
  std::vector<FactoryConfig> configs(spec.points.size());
  std::map<std::string, int> first_with_hash;
  std::vector<int> to_build;
  std::mutex log_mutex;
  auto log = [&](const std::string& line) {
    if (!options.verbose) return;
    std::lock_guard<std::mutex> lock(log_mutex);
    std::fprintf(stderr, "%s\n", line.c_str());
  };
  for (std::size_t i = 0; i < spec.points.size(); ++i) {
    SweepEntry& e = entries[i];
    e.point = spec.points[i];
    try {
      configs[i] = pointConfig(spec, e.point);
    } catch (const ConfigError& err) {
      e.status = "failed";
      e.reason = err.what();
      log("point " + std::to_string(i) + " (" + e.point.label + "): failed: " + e.reason);
      continue;
    }
    const FactoryConfig& c = configs[i];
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
    if (!fresh) {
      e.status = "duplicate";
      e.reason = "same config as point " + std::to_string(it->second);
      continue;
    }
    const std::string file = (fs::path(out_dir) / e.file).string();
    if (fs::exists(file)) {
      try {
        // Trusted only after the full independent check (`lattice-factory verify`): damaged trajectories
        // would otherwise be kept as cached.
        schema::Library lib;
        const LibraryCheckReport check = checkLibraryFile(file, {}, &lib);
        if (!check.ok()) throw std::runtime_error("verify: " + check.failures.front());
        if (lib.provenance.config_sha256 == e.config_sha256) {
          e.status = "cached";
          fillCounts(e, lib);
          log("point " + std::to_string(i) + " (" + e.point.label + "): cached " + e.file);
          continue;
        }
      } catch (const std::exception& err) {
        log("point " + std::to_string(i) + ": existing " + e.file + " is not a usable library (" + err.what() + "); rebuilding");
      }
    }
    to_build.push_back(static_cast<int>(i));
  }

  WorkerPool pool(options.worker_executable.empty() ? WorkerPool::selfExecutable() : options.worker_executable, options.workers);
  tbb::task_arena arena(options.workers);
  arena.execute([&] {
    tbb::parallel_for(0, static_cast<int>(to_build.size()), [&](int k) {
      const int i = to_build[k];
      SweepEntry& e = entries[i];
      BuildOptions bo;
      bo.workers = options.workers;
      bo.pool = &pool;
      try {
        BuildReport report;
        const schema::Library lib = buildLibrary(configs[i], bo, &report);
        schema::writeLibrary(lib, (fs::path(out_dir) / e.file).string());
        e.status = "built";
        e.build_time_s = report.wall_time_s;
        fillCounts(e, lib);
        log("point " + std::to_string(i) + " (" + e.point.label + "): built " + e.file + ", " + std::to_string(e.primitives) +
            " primitives, " + std::to_string(e.failed) + " failed OCPs");
      } catch (const std::exception& err) {
        e.status = "failed";
        e.reason = err.what();
        log("point " + std::to_string(i) + " (" + e.point.label + "): failed: " + e.reason);
      }
    });
  });
  writeIndex(entries, out_dir);
  return entries;
}

}  // namespace g2t::factory
