#pragma once
/// @file map_loader.hpp
/// Loader for occupancy maps in the ROS map_server format: a YAML file (keys image, resolution, origin,
/// negate, occupied_thresh, free_thresh, optional mode: trinary) and the PGM image it names.
/// Format: configs/scenarios/README.md.

#include <string>

#include "g2t/runtime/occupancy_grid.hpp"

namespace g2t::io {

/// Loads a map. The image path is taken relative to the YAML file's folder. A pixel's occupancy is
/// p = (maxval - value) / maxval (negate: 0) or value / maxval (negate: 1); p > occupied_thresh is
/// occupied, p < free_thresh free, anything between (unknown) is treated as occupied. The image is
/// flipped so that grid row 0 is the lowest y. Resolution in metres per pixel; origin [x, y, yaw] is the
/// world position (m) of the lower-left pixel's corner, yaw must be 0.
/// Throws InputError naming the file, the key (for YAML problems) and the problem.
runtime::OccupancyGrid loadMap(const std::string& yaml_path);

}  // namespace g2t::io
