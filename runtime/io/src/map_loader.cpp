/// @file map_loader.cpp
/// ROS map_server YAML + PGM -> runtime::OccupancyGrid (trinary mode, unknown treated as occupied).
#include "g2t/io/map_loader.hpp"

#include <cmath>
#include <filesystem>

#include "g2t/io/errors.hpp"
#include "g2t/io/pgm.hpp"
#include "yaml_map.hpp"

namespace g2t::io {

namespace fs = std::filesystem;
static_assert(kMaxPgmPixels == runtime::OccupancyGrid::kMaxCells, "one cell limit");
static_assert(runtime::OccupancyGrid::kMinResolution_m == 0.01 && runtime::OccupancyGrid::kMaxCoordinate_m == 1e6,
              "the messages below quote the limits");

runtime::OccupancyGrid loadMap(const std::string& yaml_path) {
  const detail::YamlMap map(detail::loadYamlFile(yaml_path), yaml_path, "");
  map.allowOnly({"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"});

  const std::string image = map.text("image");
  if (image.empty()) map.fail("image", "must name the PGM file");
  const double resolution = map.number("resolution");
  using runtime::OccupancyGrid;
  if (!(resolution >= OccupancyGrid::kMinResolution_m)) {
    map.fail("resolution", "must be at least 0.01 m per pixel (OccupancyGrid::kMinResolution_m, the planner's limit), got " +
                               map.text("resolution"));
  }
  const std::vector<double> origin = map.numbers("origin", 3);
  for (int i : {0, 1}) {
    if (!(std::abs(origin[i]) <= OccupancyGrid::kMaxCoordinate_m)) {
      map.fail("origin", std::string(i ? "y" : "x") + " = " + std::to_string(origin[i]) +
                             " m: must be within 1e6 m (OccupancyGrid::kMaxCoordinate_m) of the world origin");
    }
  }
  if (origin[2] != 0.0) {
    map.fail("origin", "yaw = " + std::to_string(origin[2]) + " rad: rotated maps are not supported, yaw must be 0");
  }
  const long long negate = map.integer("negate");
  if (negate != 0 && negate != 1) map.fail("negate", "must be 0 or 1");
  const double occupied_thresh = map.number("occupied_thresh");
  const double free_thresh = map.number("free_thresh");
  if (occupied_thresh < 0.0 || occupied_thresh > 1.0) map.fail("occupied_thresh", "must be in [0, 1]");
  if (free_thresh < 0.0 || free_thresh > 1.0) map.fail("free_thresh", "must be in [0, 1]");
  if (free_thresh >= occupied_thresh) {
    map.fail("free_thresh", "must be below occupied_thresh (" + std::to_string(occupied_thresh) + ")");
  }
  if (map.has("mode") && map.text("mode") != "trinary") {
    map.fail("mode", "'" + map.text("mode") + "' is not supported: only 'trinary' (the default) is");
  }

  fs::path image_path(image);
  if (image_path.is_relative()) image_path = fs::path(yaml_path).parent_path() / image_path;
  PgmImage img;
  try {
    img = readPgm(image_path.string());
  } catch (const InputError& e) {  // keep the image's own message, say which map file named it
    throw InputError(yaml_path + ": key 'image': " + e.what());
  }

  std::vector<uint8_t> cells(img.samples.size());
  const double maxval = img.maxval;
  for (int row = 0; row < img.height; ++row) {
    const int iy = img.height - 1 - row;  // image row 0 is the top: the largest y
    for (int ix = 0; ix < img.width; ++ix) {
      const double v = img.samples[static_cast<std::size_t>(row) * img.width + ix];
      const double p = negate ? v / maxval : (maxval - v) / maxval;
      const bool free = p < free_thresh;  // p > occupied_thresh: occupied; in between: unknown, also blocked
      cells[static_cast<std::size_t>(iy) * img.width + ix] = free ? 0 : 1;
    }
  }
  try {
    return runtime::OccupancyGrid(img.width, img.height, resolution, origin[0], origin[1], std::move(cells));
  } catch (const std::invalid_argument& e) {
    throw InputError(yaml_path + ": " + e.what());
  }
}

}  // namespace g2t::io
