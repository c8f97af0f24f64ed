/// @file plan_svg.cpp
/// PlanReport + map -> SVG picture in the style of the paper's Figs. 5-7.
#include <cmath>
#include <stdexcept>

#include "output_file.hpp"
#include "g2t/io/plan_output.hpp"
#include "g2t/model/body_poses.hpp"
#include "g2t/model/equilibrium.hpp"
#include "plan_checks.hpp"
#include "svg_builder.hpp"
#include "svg_map.hpp"

namespace g2t::io {

namespace {

using detail::fmt;
using detail::SvgBuilder;
using detail::SvgFrame;
using Pts = std::vector<std::pair<double, double>>;

constexpr const char* kForward = "#1864ab";
constexpr const char* kBackward = "#e8590c";
constexpr const char* kStart = "#2b8a3e";
constexpr const char* kGoal = "#6741d9";
constexpr const char* kOutline = "#495057";
constexpr const char* kText = "#212529";

std::string dirColour(int direction) { return direction > 0 ? kForward : kBackward; }

Pts corners(const SvgFrame& f, const std::array<model::Point<double>, 4>& c) {
  Pts p;
  for (const auto& q : c) p.emplace_back(f.px(q.x), f.py(q.y));
  return p;
}

void drawRig(SvgBuilder& svg, const SvgFrame& f, const model::VehicleParams& v, const model::Pose<double>& pose,
             const std::string& attrs) {
  const model::FootprintPolygons fp = model::footprintPolygons(v, pose);
  svg.polygon(corners(f, fp.trailer), attrs);
  svg.polygon(corners(f, fp.dolly), attrs);
  svg.polygon(corners(f, fp.truck), attrs);
}

model::Pose<double> endpointPose(const model::VehicleParams& v, const PlanEndpoint& e, const char* which) {
  model::Equilibrium eq;
  try {
    eq = model::equilibrium(v.geometry, e.steering);
  } catch (const std::domain_error& err) {
    throw std::invalid_argument(std::string("plan report: ") + which + " steering: " + err.what());
  }
  model::Pose<double> p;
  p << e.x, e.y, e.heading, eq.beta3e, eq.beta2e;
  return p;
}

/// An arrow of `length_px` from world point (x, y) along world heading `h`.
void arrow(SvgBuilder& svg, const SvgFrame& f, double x, double y, double h, double length_px, const std::string& colour,
           double width) {
  const double x0 = f.px(x), y0 = f.py(y), ux = std::cos(h), uy = -std::sin(h);
  const double x1 = x0 + ux * length_px, y1 = y0 + uy * length_px, head = 4.0 + 2.5 * width;
  svg.line(x0, y0, x1 - ux * head * 0.8, y1 - uy * head * 0.8,
           "stroke=\"" + colour + "\" stroke-width=\"" + fmt(width) + "\" stroke-linecap=\"round\"");
  svg.polygon({{x1, y1},
               {x1 - ux * head - uy * head * 0.55, y1 - uy * head + ux * head * 0.55},
               {x1 - ux * head + uy * head * 0.55, y1 - uy * head - ux * head * 0.55}},
              "fill=\"" + colour + "\"");
}

void cross(SvgBuilder& svg, double x, double y, const std::string& colour) {
  const std::string a = "stroke=\"" + colour + "\" stroke-width=\"2\" stroke-linecap=\"round\"";
  svg.line(x - 5, y - 5, x + 5, y + 5, a);
  svg.line(x - 5, y + 5, x + 5, y - 5, a);
}

void label(SvgBuilder& svg, double x, double y, const std::string& text, const std::string& colour) {
  svg.text(x, y, text,
           "font-size=\"13\" font-weight=\"bold\" fill=\"" + colour +
               "\" stroke=\"#ffffff\" stroke-width=\"3\" paint-order=\"stroke\" stroke-linejoin=\"round\"");
}

/// The trailer-axle path: a white casing, then one polyline per run of equal direction, chevrons showing
/// the travel sense every `spacing` metres, and circles where the direction changes.
void drawPath(SvgBuilder& svg, const SvgFrame& f, const std::vector<PlanSample>& path, double spacing) {
  if (path.size() < 2) return;
  Pts all;
  for (const PlanSample& p : path) all.emplace_back(f.px(p.x3), f.py(p.y3));
  svg.polyline(all, "fill=\"none\" stroke=\"#ffffff\" stroke-width=\"6\" stroke-linejoin=\"round\" stroke-linecap=\"round\"");
  std::vector<std::size_t> cusps;
  for (std::size_t begin = 0; begin + 1 < path.size();) {
    std::size_t end = begin + 1;
    while (end + 1 < path.size() && path[end + 1].direction == path[begin + 1].direction) ++end;
    const int dir = path[begin + 1].direction;  // a segment takes the direction of the sample it leads to
    svg.polyline(Pts(all.begin() + begin, all.begin() + end + 1),
                 "class=\"" + std::string(dir > 0 ? "forward" : "backward") + "\" fill=\"none\" stroke=\"" +
                     dirColour(dir) + "\" stroke-width=\"3\" stroke-linejoin=\"round\" stroke-linecap=\"round\"");
    if (end + 1 < path.size()) cusps.push_back(end);
    begin = end;
  }
  for (double s = path.front().s + 0.5 * spacing; s < path.back().s; s += spacing) {
    std::size_t i = 1;
    while (i + 1 < path.size() && path[i].s < s) ++i;
    const double dx = all[i].first - all[i - 1].first, dy = all[i].second - all[i - 1].second;
    const double n = std::hypot(dx, dy);
    if (n < 1e-6) continue;
    const double ux = dx / n, uy = dy / n, cx = all[i].first, cy = all[i].second, h = 6.0;
    svg.polyline({{cx - ux * h - uy * h * 0.7, cy - uy * h + ux * h * 0.7}, {cx, cy},
                  {cx - ux * h + uy * h * 0.7, cy - uy * h - ux * h * 0.7}},
                 "fill=\"none\" stroke=\"" + dirColour(path[i].direction) +
                     "\" stroke-width=\"2.2\" stroke-linecap=\"round\" stroke-linejoin=\"round\"");
  }
  for (std::size_t i : cusps) {
    svg.circle(all[i].first, all[i].second, 4.5, "fill=\"#ffffff\" stroke=\"" + std::string(kText) + "\" stroke-width=\"1.8\"");
  }
}

std::string number(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

void drawLegend(SvgBuilder& svg, double x, double y, double spacing, bool has_offsets) {
  constexpr double kCharPx = 7.6, kGap = 22;  // approximate text advance at 13 px; space between items
  const std::string t = "font-size=\"13\" fill=\"" + std::string(kText) + "\" dominant-baseline=\"middle\"";
  auto lineItem = [&](const char* colour, const std::string& name) {
    svg.line(x, y, x + 28, y, "stroke=\"" + std::string(colour) + "\" stroke-width=\"3\" stroke-linecap=\"round\"");
    svg.text(x + 34, y + 1, name, t);
    x += 34 + kCharPx * name.size() + kGap;
  };
  auto boxItem = [&](const char* colour, const std::string& extra, const std::string& name) {
    svg.rect(x, y - 7, 24, 14, "fill=\"" + std::string(colour) + "\" fill-opacity=\"0.18\" stroke=\"" + colour +
                                  "\" stroke-width=\"1.8\" " + extra);
    svg.text(x + 30, y + 1, name, t);
    x += 30 + kCharPx * name.size() + kGap;
  };
  lineItem(kForward, "forward");
  lineItem(kBackward, "backward");
  svg.circle(x + 6, y, 4.5, "fill=\"#ffffff\" stroke=\"" + std::string(kText) + "\" stroke-width=\"1.8\"");
  svg.text(x + 16, y + 1, "direction change", t);
  x += 16 + kCharPx * 16 + kGap;
  boxItem(kStart, "", "start");
  boxItem(kGoal, "stroke-dasharray=\"4 2\"", "goal");
  svg.rect(x, y - 7, 24, 14, "fill=\"none\" stroke=\"" + std::string(kOutline) + "\" stroke-width=\"1\"");
  const std::string every = "vehicle every " + number(spacing, spacing == std::round(spacing) ? 0 : 1) + " m";
  svg.text(x + 30, y + 1, every, t);
  x += 30 + kCharPx * every.size() + kGap;
  if (has_offsets) {
    cross(svg, x + 6, y, kText);
    svg.text(x + 16, y + 1, "requested (before snapping)", t);
  }
}

void drawScaleBar(SvgBuilder& svg, double right, double y, double scale_px_per_m, double map_width_m) {
  const double len = detail::niceStep(map_width_m / 6.0), w = len * scale_px_per_m, x = right - w;
  const std::string t = "font-size=\"12\" fill=\"" + std::string(kText) + "\" text-anchor=\"middle\"";
  svg.rect(x, y - 3, w / 2, 6, "fill=\"" + std::string(kText) + "\"");
  svg.rect(x + w / 2, y - 3, w / 2, 6, "fill=\"#ffffff\" stroke=\"" + std::string(kText) + "\" stroke-width=\"1\"");
  svg.rect(x, y - 3, w, 6, "fill=\"none\" stroke=\"" + std::string(kText) + "\" stroke-width=\"1\"");
  auto num = [](double v) { return std::to_string(static_cast<long long>(std::llround(v))); };
  svg.text(x, y - 8, "0", t);
  svg.text(x + w / 2, y - 8, len / 2 >= 1 ? num(len / 2) : fmt(len / 2), t);
  svg.text(x + w, y - 8, (len >= 1 ? num(len) : fmt(len)) + " m", t);
}


}  // namespace

void writePlanSvg(const PlanReport& r, const runtime::OccupancyGrid& map, const model::VehicleParams& vehicle,
                  const std::string& path, const SvgOptions& opt) {
  detail::checkReport(r);
  if (!(std::isfinite(opt.outline_spacing_m) && opt.outline_spacing_m > 0.0)) {
    throw std::invalid_argument("SVG options: outline_spacing_m must be a positive number of metres");
  }
  if (!(std::isfinite(opt.max_width_px) && opt.max_width_px >= 100.0)) {
    throw std::invalid_argument("SVG options: max_width_px must be at least 100");
  }
  if (map.width() <= 0) throw std::invalid_argument("SVG: the occupancy grid is empty");
  const model::Pose<double> start = endpointPose(vehicle, r.start, "start");
  const model::Pose<double> goal = endpointPose(vehicle, r.goal, "goal");

  SvgFrame f;
  f.x0 = map.originX();
  f.y0 = map.originY();
  f.width_m = map.width() * map.resolution();
  f.height_m = map.height() * map.resolution();
  f.scale = std::min(opt.max_width_px / f.width_m, opt.max_width_px / f.height_m);
  const double title_h = 64, bottom_h = 64, margin = 24;
  const double map_w = f.width_m * f.scale, map_h = f.height_m * f.scale;
  const double canvas_w = std::max(map_w + 2 * margin, 1000.0);
  f.left = std::round((canvas_w - map_w) / 2);
  f.top = title_h;
  SvgBuilder svg(canvas_w, title_h + map_h + bottom_h);
  svg.rect(0, 0, canvas_w, title_h + map_h + bottom_h, "fill=\"#ffffff\"");

  // Title: scenario, status, cost, planning time, search effort.
  const double path_len = r.path.empty() ? 0.0 : r.path.back().s - r.path.front().s;
  svg.text(f.left, 28, (r.scenario.empty() ? std::string("plan") : r.scenario) + "  \u2014  " + r.status,
           "font-size=\"20\" font-weight=\"bold\" fill=\"" + std::string(kText) + "\"");
  svg.text(f.left, 50,
           "cost " + number(r.cost, 2) + "   \u00b7   planning time " + number(r.planning_time_ms, 1) +
               " ms   \u00b7   path length " + number(path_len, 1) + " m   \u00b7   " + std::to_string(r.primitives.size()) +
               " primitives   \u00b7   " + std::to_string(r.expanded_states) + " expanded states   \u00b7   " +
               std::to_string(r.evaluated_edges) + " evaluated edges" +
               (r.library.empty() ? std::string() : "   \u00b7   library " + r.library),
           "font-size=\"13\" fill=\"#495057\"");

  detail::drawMap(svg, map, f);
  svg.open("defs");
  svg.open("clipPath id=\"map-area\"");
  svg.rect(f.left, f.top, map_w, map_h, "");
  svg.close("clipPath");
  svg.close("defs");
  svg.open("g clip-path=\"url(#map-area)\"");

  // Vehicle outlines along the path, every outline_spacing_m of trailer arc length.
  svg.open("g class=\"outlines\" fill=\"#ffffff\" fill-opacity=\"0.35\" stroke=\"" + std::string(kOutline) +
           "\" stroke-width=\"1\" stroke-linejoin=\"round\"");
  if (!r.path.empty()) {
    double next = r.path.front().s + opt.outline_spacing_m;
    for (const PlanSample& p : r.path) {
      if (p.s < next) continue;
      if (r.path.back().s - p.s < 0.5 * opt.outline_spacing_m) break;  // the goal outline is drawn below
      model::Pose<double> pose;
      pose << p.x3, p.y3, p.theta3, p.beta3, p.beta2;
      drawRig(svg, f, vehicle, pose, "");
      next += opt.outline_spacing_m;
    }
  }
  svg.close("g");

  // Goal: the trailer's slot as a dashed box with a heading arrow, and the rig standing in it.
  const model::FootprintPolygons goal_fp = model::footprintPolygons(vehicle, goal);
  svg.polygon(corners(f, goal_fp.trailer), "fill=\"" + std::string(kGoal) + "\" fill-opacity=\"0.15\" stroke=\"" + kGoal +
                                                "\" stroke-width=\"2\" stroke-dasharray=\"6 3\"");
  drawRig(svg, f, vehicle, goal, "fill=\"none\" stroke=\"" + std::string(kGoal) + "\" stroke-width=\"1.4\"");
  drawRig(svg, f, vehicle, start,
          "fill=\"" + std::string(kStart) + "\" fill-opacity=\"0.12\" stroke=\"" + kStart + "\" stroke-width=\"1.6\"");

  if (r.lattice_path.size() >= 2) {  // the lattice plan a refined path came from, faint beneath it
    std::vector<std::pair<double, double>> pts;
    for (const PlanSample& p : r.lattice_path) pts.emplace_back(f.px(p.x3), f.py(p.y3));
    svg.polyline(pts, "class=\"lattice\" fill=\"none\" stroke=\"#868e96\" stroke-opacity=\"0.55\" stroke-width=\"2\" "
                      "stroke-dasharray=\"5 4\" stroke-linejoin=\"round\"");
  }
  drawPath(svg, f, r.path, opt.outline_spacing_m);

  const double arrow_px = std::max(24.0, 0.55 * (vehicle.footprint.trailer.x_max - vehicle.footprint.trailer.x_min) * f.scale);
  arrow(svg, f, r.start.x, r.start.y, r.start.heading, arrow_px, kStart, 2.5);
  arrow(svg, f, r.goal.x, r.goal.y, r.goal.heading, arrow_px, kGoal, 2.5);
  // The requested position, where snapping moved it (a heading-only change is visible from the arrow).
  auto snapped = [](const PlanEndpoint& e) { return std::hypot(e.dx, e.dy) > 1e-3; };
  if (snapped(r.start)) cross(svg, f.px(r.start.x - r.start.dx), f.py(r.start.y - r.start.dy), kStart);
  if (snapped(r.goal)) cross(svg, f.px(r.goal.x - r.goal.dx), f.py(r.goal.y - r.goal.dy), kGoal);
  const bool has_offsets = snapped(r.start) || snapped(r.goal);
  // Labels behind the trailer axle, opposite to the heading, where the rig is not.
  auto behind = [&](const PlanEndpoint& e, const char* text, const char* colour) {
    const double d = 28 + (-vehicle.footprint.trailer.x_min) * f.scale;
    const double x = f.px(e.x) - std::cos(e.heading) * d, y = f.py(e.y) + std::sin(e.heading) * d;
    label(svg, x - 3.8 * std::string(text).size(), y + 4, text, colour);
  };
  behind(r.start, "start", kStart);
  behind(r.goal, "goal", kGoal);
  svg.close("g");

  const double band = f.top + map_h + 36;
  drawLegend(svg, f.left, band, opt.outline_spacing_m, has_offsets);
  drawScaleBar(svg, f.left + map_w, band + 4, f.scale, f.width_m);

  detail::writeOutputFile(path, svg.finish());
}

}  // namespace g2t::io
