#pragma once
/// @file vehicle.hpp
/// The physical description of a general 2-trailer rig (truck with off-axle hitch, dolly, semitrailer):
/// geometry of eq. (1), the limits of Section IV and the rectangular footprint of each body.
///
/// Units: metres and radians; omega in rad per metre of truck travel (|v| = 1 after time scaling),
/// u in rad/m^2. Body frames: x forward along the body's axis, y to the left, origin at the body's axle
/// (trailer: rear axle, dolly: dolly axle, truck: rear axle).

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace g2t::model {

/// Lengths of the paper's Fig. 1, in metres.
struct Geometry {
  double L1 = 4.66;  ///< truck wheelbase: rear axle to front axle
  double L2 = 3.75;  ///< dolly axle to the truck's off-axle hitch
  double L3 = 7.59;  ///< trailer rear axle to dolly axle
  double M1 = 0.8;   ///< off-axle hitch length, behind the truck's rear axle (> 0 behind)
};

/// Bounds of eq. (4). Angles in radians; omega in rad/m, u in rad/m^2 (time is arc length of the truck).
struct Limits {
  double beta3_max = M_PI / 2;  ///< |trailer-dolly angle|
  double beta2_max = M_PI / 2;  ///< |dolly-truck angle|
  double alpha_max = M_PI / 4;  ///< physical steering limit
  double alpha_margin = 0.8;    ///< primitives use |alpha| <= alpha_margin * alpha_max (20 % kept for a controller)
  double omega_max = 1.5;       ///< |steering rate|
  double u_max = 40.0;          ///< |steering acceleration|

  /// The steering bound the primitives respect: alpha_margin * alpha_max.
  double alphaBound() const { return alpha_margin * alpha_max; }
};

/// An axis-aligned rectangle in a body frame: x from x_min to x_max (metres), y within +-width/2.
struct BodyRect {
  double x_min = 0.0;
  double x_max = 0.0;
  double width = 0.0;
};

/// Footprint of the three bodies. Defaults: the paper's full-size rig (2.6 m wide truck and trailer,
/// trailer from 1.5 m behind its axle to 1.0 m ahead of the dolly axle, truck from 1.0 m behind its rear
/// axle to 1.5 m ahead of its front axle, a 2 m square dolly centred on its axle).
struct Footprint {
  BodyRect trailer{-1.5, 7.59 + 1.0, 2.6};
  BodyRect dolly{-1.0, 1.0, 2.0};
  BodyRect truck{-1.0, 4.66 + 1.5, 2.6};
};

/// Everything the model, the factory and the runtime need to know about one rig.
struct VehicleParams {
  std::string name = "paper_truck";
  Geometry geometry;
  Limits limits;
  Footprint footprint;
};

namespace detail {
inline void require(bool ok, const std::string& what, double value, const std::string& reason) {
  if (!ok) {
    std::ostringstream os;
    os.precision(10);
    os << what << " = " << value << ": " << reason;
    throw std::invalid_argument(os.str());
  }
}
}  // namespace detail

/// Throws std::invalid_argument naming the first bad value. Checks signs, finiteness and the physical
/// consistency the model needs (L2 > M1 so that the dolly can align, margins in (0, 1]).
inline void validate(const VehicleParams& v) {
  using detail::require;
  const Geometry& g = v.geometry;
  const std::pair<const char*, double> lengths[] = {{"L1", g.L1}, {"L2", g.L2}, {"L3", g.L3}};
  for (const auto& [name, val] : lengths) {
    require(std::isfinite(val) && val > 0.0, std::string("geometry.") + name, val, "must be a positive length in metres");
  }
  require(std::isfinite(g.M1) && g.M1 >= 0.0, "geometry.M1", g.M1, "must be >= 0 (hitch behind the truck's rear axle)");
  require(g.M1 < g.L2, "geometry.M1", g.M1, "must be shorter than L2 = " + std::to_string(g.L2) + " m (the dolly could not align)");
  const Limits& l = v.limits;
  require(l.beta3_max > 0.0 && l.beta3_max <= M_PI / 2 + 1e-12, "limits.beta3_max", l.beta3_max, "must be in (0, pi/2]");
  require(l.beta2_max > 0.0 && l.beta2_max <= M_PI / 2 + 1e-12, "limits.beta2_max", l.beta2_max, "must be in (0, pi/2]");
  require(l.alpha_max > 0.0 && l.alpha_max < M_PI / 2, "limits.alpha_max", l.alpha_max, "must be in (0, pi/2)");
  require(l.alpha_margin > 0.0 && l.alpha_margin <= 1.0, "limits.alpha_margin", l.alpha_margin, "must be in (0, 1]");
  require(std::isfinite(l.omega_max) && l.omega_max > 0.0, "limits.omega_max", l.omega_max, "must be positive");
  require(std::isfinite(l.u_max) && l.u_max > 0.0, "limits.u_max", l.u_max, "must be positive");
  const std::pair<const char*, BodyRect> bodies[] = {
      {"trailer", v.footprint.trailer}, {"dolly", v.footprint.dolly}, {"truck", v.footprint.truck}};
  for (const auto& [name, r] : bodies) {
    const std::string key = std::string("footprint.") + name;
    require(std::isfinite(r.width) && r.width > 0.0, key + ".width", r.width, "must be positive");
    require(std::isfinite(r.x_min) && std::isfinite(r.x_max) && r.x_max > r.x_min, key + ".x_max", r.x_max,
            "must be greater than x_min = " + std::to_string(r.x_min));
  }
}

}  // namespace g2t::model
