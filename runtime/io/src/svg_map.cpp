/// @file svg_map.cpp
#include "svg_map.hpp"

#include <cmath>
#include <map>
#include <utility>

namespace g2t::io::detail {

namespace {
constexpr const char* kFree = "#fbfaf6";
constexpr const char* kOccupied = "#7a1c1c";
constexpr const char* kGridLine = "#e4e0d6";
}  // namespace

double niceStep(double approx) {
  const double p = std::pow(10.0, std::floor(std::log10(approx)));
  const double m = approx / p;
  return (m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0) * p;
}

int drawMap(SvgBuilder& svg, const runtime::OccupancyGrid& map, const SvgFrame& f) {
  svg.comment("map: " + std::to_string(map.width()) + " x " + std::to_string(map.height()) + " cells of " +
              fmt(map.resolution()) + " m");
  svg.rect(f.left, f.top, f.width_m * f.scale, f.height_m * f.scale, std::string("fill=\"") + kFree + "\"");

  // Light grid lines at round world coordinates.
  const double step = niceStep(std::max(f.width_m, f.height_m) / 10.0);
  svg.open(std::string("g stroke=\"") + kGridLine + "\" stroke-width=\"0.6\"");
  for (double x = std::ceil(f.x0 / step) * step; x <= f.x0 + f.width_m + 1e-9; x += step) {
    svg.line(f.px(x), f.py(f.y0), f.px(x), f.py(f.y0 + f.height_m), "");
  }
  for (double y = std::ceil(f.y0 / step) * step; y <= f.y0 + f.height_m + 1e-9; y += step) {
    svg.line(f.px(f.x0), f.py(y), f.px(f.x0 + f.width_m), f.py(y), "");
  }
  svg.close("g");

  // Occupied cells: horizontal runs per row; a run repeated exactly in the next row grows downwards.
  svg.open(std::string("g fill=\"") + kOccupied + "\" shape-rendering=\"crispEdges\"");
  const double res = map.resolution();
  int rects = 0;
  std::map<std::pair<int, int>, int> open;  // (ix_begin, ix_end) -> lowest row iy of the block
  auto emit = [&](int ix0, int ix1, int iy_low, int iy_high) {
    const double x = map.originX() + ix0 * res, y_top = map.originY() + (iy_high + 1) * res;
    svg.rect(f.px(x), f.py(y_top), (ix1 - ix0) * res * f.scale, (iy_high - iy_low + 1) * res * f.scale, "");
    ++rects;
  };
  for (int iy = 0; iy <= map.height(); ++iy) {
    std::map<std::pair<int, int>, int> next;
    if (iy < map.height()) {
      for (int ix = 0; ix < map.width();) {
        if (!map.occupied(ix, iy)) {
          ++ix;
          continue;
        }
        const int begin = ix;
        while (ix < map.width() && map.occupied(ix, iy)) ++ix;
        const auto key = std::make_pair(begin, ix);
        const auto it = open.find(key);
        next[key] = it != open.end() ? it->second : iy;
        if (it != open.end()) open.erase(it);
      }
    }
    for (const auto& [run, iy_low] : open) emit(run.first, run.second, iy_low, iy - 1);
    open.swap(next);
  }
  svg.close("g");
  svg.rect(f.left, f.top, f.width_m * f.scale, f.height_m * f.scale, "fill=\"none\" stroke=\"#444\" stroke-width=\"1\"");
  return rects;
}

}  // namespace g2t::io::detail
