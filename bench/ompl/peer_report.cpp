// The peer benchmark's CSV and Markdown; see peer_report.hpp.
#include "peer_report.hpp"

#include <fstream>
#include <sstream>

namespace g2t::bench {
namespace {
std::string num(double v) { return std::isfinite(v) ? fmt(v, 3) : std::string(); }

const OurRow* oursFor(const PeerReport& r, const std::string& scenario) {
  for (const OurRow& x : r.ours) {
    if (x.scenario == scenario) return &x;
  }
  return nullptr;
}

/// a / b for the glance table: "n/a" when OMPL never solved (b has no value), "-" when ours failed.
std::string ratio(double a, double b, bool ompl_solved) {
  if (!ompl_solved) return "n/a";
  return fmt(a / b, 2);
}

void glance(std::ostream& md, const PeerReport& r) {
  md << "## At a glance: ours / OMPL per scenario\n\n"
     << "time ratio = our median planning time / OMPL's median time to first solution (< 1: ours faster); "
        "cost ratio = our cost / OMPL's median trailer path length (the issue's measure; our cost also "
        "counts the backward factor and switch penalties); length ratio = our trailer path length / OMPL's "
        "(like for like). OMPL medians are over its solved runs only (see its success rate); n/a: OMPL never "
        "solved the scenario.\n\n"
     << "| scenario | OMPL planner | OMPL solved | ours ms | OMPL ms | time ratio | our cost m | our length m "
        "| OMPL length m | cost ratio | length ratio |\n"
     << "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const OmplRow& o : r.ompl) {
    const OurRow* us = oursFor(r, o.scenario);
    const double t = us ? us->time_ms.median : NAN, c = us ? us->cost : NAN, l = us ? us->length : NAN;
    const bool solved = o.solved > 0;
    md << "| " << o.scenario << " | " << o.planner << " | " << o.solved << "/" << o.runs << " | " << fmt(t, 0)
       << " | " << fmt(o.time_ms.median, 0, "n/a") << " | " << ratio(t, o.time_ms.median, solved) << " | "
       << fmt(c) << " | " << fmt(l) << " | " << fmt(o.length_m.median, 1, "n/a") << " | "
       << ratio(c, o.length_m.median, solved) << " | " << ratio(l, o.length_m.median, solved) << " |\n";
  }
}

void oursTable(std::ostream& md, const PeerReport& r) {
  md << "\n## Planner: ours (lattice A*, warm Planner, fresh plan per run) beside the paper\n\n"
     << "| scenario | found | median ms | min ms | max ms | of which obstacle field ms (median) | expanded | "
        "evaluated edges | cost m | path length m | direction switches | paper ms | paper expanded edges |\n"
     << "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const OurRow& o : r.ours) {
    md << "| " << o.scenario << " | " << o.found << "/" << o.runs << (o.found < o.runs ? " (" + o.status + ")" : "")
       << " | " << fmt(o.time_ms.median, 0) << " | " << fmt(o.time_ms.min, 0) << " | " << fmt(o.time_ms.max, 0)
       << " | " << fmt(o.heuristic_ms.median, 0) << " | " << fmt(o.expanded, 0) << " | " << fmt(o.edges, 0) << " | "
       << fmt(o.cost) << " | " << fmt(o.length) << " | " << fmt(o.switches, 0) << " | "
       << (o.reference ? fmt(o.reference->planning_time_ms, 0) : "-") << " | "
       << (o.reference ? std::to_string(o.reference->expanded_edges) : "-") << " |\n";
  }
  md << "\nSetup, once (not in the planning times): library `" << r.library_path << "` (" << r.primitives
     << " primitives) load " << fmt(r.load_ms, 0) << " ms, Planner construction " << fmt(r.construct_ms, 0)
     << " ms, swept-footprint table (once per map resolution) " << fmt(r.table_ms, 0) << " ms; per-map collision checker:";
  for (const OurRow& o : r.ours) md << " " << o.scenario << " " << fmt(o.map_precompute_ms, 0) << " ms;";
  md << " paper figures: " << (r.ours.empty() || !r.ours.front().reference ? "-" : r.ours.front().reference->cpu)
     << ".\n";
}

void omplTable(std::ostream& md, const PeerReport& r) {
  const RigOmplOptions& o = r.ompl_options;
  md << "\n## OMPL peer (SE2 x R^2, eq. (1) by RK4, same footprint, " << fmt(r.ompl_limit_s, 0)
     << " s limit per run)\n\n"
     << "| scenario | planner | success rate | median ms to first solution | min ms | max ms | median path length m | "
        "median direction switches | unsolved: median closest goal distance |\n"
     << "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const OmplRow& x : r.ompl) {
    md << "| " << x.scenario << " | " << x.planner << " | " << x.solved << "/" << x.runs << " | "
       << fmt(x.time_ms.median, 0) << " | " << fmt(x.time_ms.min, 0) << " | " << fmt(x.time_ms.max, 0) << " | "
       << fmt(x.length_m.median) << " | " << fmt(x.switches.median, 0) << " | " << fmt(x.miss.median, 2) << " |\n";
  }
  md << "\nOMPL setup (bench/ompl/README.md says why): propagation step " << fmt(o.propagation_step_m, 2)
     << " m of truck travel; a control is held " << fmt(o.min_control_steps * o.propagation_step_m, 1) << " ... "
     << fmt(o.max_control_steps * o.propagation_step_m, 1) << " m (" << o.min_control_steps << " ... "
     << o.max_control_steps << " steps); goal box " << fmt(o.goal.position_m, 2) << " m, " << fmt(o.goal.angle_rad, 2)
     << " rad on theta3, beta3, beta2. Planner parameters as set:";
  for (const auto& [name, settings] : r.planner_settings) md << " " << name << ": " << settings << ";";
  md << " (KPIECE1's goal_bias is the probability of expanding from one of the motions closest to the goal; it "
        "never samples the goal.)\n";
  md << "\nClosest goal distance of an unsolved run: position error m + " << fmt(o.heading_weight_m_per_rad, 0)
     << " m/rad x |theta3 error| + " << fmt(o.joint_weight_m_per_rad, 0)
     << " m/rad x (|beta3 error| + |beta2 error|) of the state nearest the goal.\n";
  md << "\nFootprint consistency (peer raster vs runtime checker at the snapped start / goal):";
  for (const std::string& c : r.consistency) md << " " << c << ";";
  md << "\n\nCaveats: OMPL's controls are piecewise-constant steering (no steering-rate or acceleration limit, unlike "
        "the primitives), its goal is a box while ours is an exact lattice state, its paths are not simplified, "
        "and its validity is checked every propagation step rather than over a conservatively swept footprint.\n";
}
}  // namespace

void writeCsv(const std::string& path, const PeerReport& r) {
  std::ofstream csv(path);
  csv << "scenario,planner,runs,successes,success_rate,time_median_ms,time_min_ms,time_max_ms,expanded,"
         "evaluated_edges,cost_m,path_length_m,direction_switches,library_load_ms,footprint_table_ms,"
         "map_precompute_ms,paper_time_ms,paper_expanded_edges,time_ratio_ours_to_this,cost_ratio_ours_to_this,"
         "length_ratio_ours_to_this\n";
  for (const OurRow& o : r.ours) {
    csv << o.scenario << ",lattice," << o.runs << ',' << o.found << ',' << num(double(o.found) / o.runs) << ','
        << num(o.time_ms.median) << ',' << num(o.time_ms.min) << ',' << num(o.time_ms.max) << ',' << num(o.expanded)
        << ',' << num(o.edges) << ',' << num(o.cost) << ',' << num(o.length) << ',' << num(o.switches) << ','
        << num(r.load_ms) << ',' << num(r.table_ms) << ',' << num(o.map_precompute_ms) << ','
        << (o.reference ? num(o.reference->planning_time_ms) : "") << ','
        << (o.reference ? std::to_string(o.reference->expanded_edges) : "") << ",,,\n";
  }
  for (const OmplRow& o : r.ompl) {
    const OurRow* us = oursFor(r, o.scenario);
    const double t = us ? us->time_ms.median : NAN, c = us ? us->cost : NAN, l = us ? us->length : NAN;
    csv << o.scenario << ",ompl_" << o.planner << ',' << o.runs << ',' << o.solved << ','
        << num(double(o.solved) / o.runs) << ',' << num(o.time_ms.median) << ',' << num(o.time_ms.min) << ','
        << num(o.time_ms.max) << ",,,," << num(o.length_m.median) << ',' << num(o.switches.median) << ",,,,,,"
        << num(t / o.time_ms.median) << ',' << num(c / o.length_m.median) << ',' << num(l / o.length_m.median) << '\n';
  }
}

std::string markdown(const PeerReport& r) {
  std::ostringstream md;
  md << "Planner runs: " << r.machine << ". Times are wall-clock ms on this shared machine; compare ratios, "
        "not absolutes.\n\n";
  glance(md, r);
  oursTable(md, r);
  omplTable(md, r);
  return md.str();
}

}  // namespace g2t::bench
