#include "yard_generator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "g2t/common/files.hpp"  // g2t::common::writeFileAtomically (the project's one atomic writer)

namespace g2t::yards {

using runtime::CollisionChecker;
using runtime::ContinuousState;
using runtime::LatticeState;
using runtime::OccupancyGrid;

namespace {

/// SplitMix64 (Steele, Lea, Flood 2014): a fully specified 64-bit generator.
class Rng {
 public:
  explicit Rng(uint64_t seed) : s_(seed) {}
  uint64_t next() {
    uint64_t z = (s_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1), 53 bits.
  double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double range(double lo, double hi) { return lo + (hi - lo) * unit(); }
  /// Uniform integer in [lo, hi].
  int pick(int lo, int hi) { return lo + static_cast<int>(unit() * (hi - lo + 1)); }
  bool chance(double p) { return unit() < p; }

 private:
  uint64_t s_;
};

/// A map under construction: cells of `res` m, row 0 the lowest y.
struct Canvas {
  int n = 0;
  double res = 0.25;
  std::vector<uint8_t> cells;
  Canvas(double size_m, double res_m) : n(static_cast<int>(std::lround(size_m / res_m))), res(res_m) {
    cells.assign(static_cast<std::size_t>(n) * n, 0);
  }
  /// Marks (value 1) or clears (0) every cell overlapping [x0, x1) x [y0, y1), m; clipped to the map.
  void rect(double x0, double y0, double x1, double y1, uint8_t v = 1) {
    const int i0 = std::max(0, static_cast<int>(std::floor(x0 / res)));
    const int j0 = std::max(0, static_cast<int>(std::floor(y0 / res)));
    const int i1 = std::min(n, static_cast<int>(std::ceil(x1 / res)));
    const int j1 = std::min(n, static_cast<int>(std::ceil(y1 / res)));
    for (int j = j0; j < j1; ++j) {
      for (int i = i0; i < i1; ++i) cells[static_cast<std::size_t>(j) * n + i] = v;
    }
  }
  /// Clears every cell lying entirely inside [x0, x1) x [y0, y1), m (so that a cleared opening is never
  /// wider than asked).
  void clearInside(double x0, double y0, double x1, double y1) {
    const int i0 = std::max(0, static_cast<int>(std::ceil(x0 / res)));
    const int j0 = std::max(0, static_cast<int>(std::ceil(y0 / res)));
    const int i1 = std::min(n, static_cast<int>(std::floor(x1 / res)));
    const int j1 = std::min(n, static_cast<int>(std::floor(y1 / res)));
    for (int j = j0; j < j1; ++j) {
      for (int i = i0; i < i1; ++i) cells[static_cast<std::size_t>(j) * n + i] = 0;
    }
  }
  void border(double t) {
    const double s = n * res;
    rect(0, 0, s, t);
    rect(0, s - t, s, s);
    rect(0, 0, t, s);
    rect(s - t, 0, s, s);
  }
  std::size_t occupiedCount() const { return static_cast<std::size_t>(std::count(cells.begin(), cells.end(), 1)); }
  double fraction() const { return static_cast<double>(occupiedCount()) / static_cast<double>(cells.size()); }
};

/// An axis-aligned box, m.
struct Box {
  double x0, y0, x1, y1;
  bool contains(double x, double y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

constexpr double kNoHeading = 1e9;  // "any heading" in a pose request

}  // namespace

const char* toString(YardClass c) {
  switch (c) {
    case YardClass::kRect5: return "rect5";
    case YardClass::kRect10: return "rect10";
    case YardClass::kRect20: return "rect20";
    case YardClass::kTrailerYard: return "trailer_yard";
    case YardClass::kCorridor: return "corridor";
    case YardClass::kGates: return "gates";
    case YardClass::kUnreachable: return "unreachable";
  }
  return "unknown";
}

std::vector<YardClass> allYardClasses() {
  return {YardClass::kRect5,    YardClass::kRect10, YardClass::kRect20,     YardClass::kTrailerYard,
          YardClass::kCorridor, YardClass::kGates,  YardClass::kUnreachable};
}

YardClass parseYardClass(const std::string& name) {
  std::string valid;
  for (YardClass c : allYardClasses()) {
    if (name == toString(c)) return c;
    valid += std::string(valid.empty() ? "" : ", ") + toString(c);
  }
  throw std::invalid_argument("yard class '" + name + "' is unknown (valid: " + valid + ")");
}

uint64_t instanceSeed(uint64_t base, int index) {
  Rng r(base + static_cast<uint64_t>(index));
  return r.next();
}

YardGenerator::YardGenerator(const runtime::PrimitiveSet& set, const runtime::SweptFootprints& footprints,
                             const YardOptions& options)
    : set_(&set), fp_(&footprints), opt_(options) {
  if (!(options.size_m > 0.0 && options.resolution_m > 0.0 && options.size_m / options.resolution_m <= 20000.0)) {
    throw std::invalid_argument("yard generator: size_m and resolution_m must be positive (at most 20000 cells a side)");
  }
  const OccupancyGrid probe(1, 1, options.resolution_m, 0.0, 0.0, {0});
  if (!footprints.compatibleWith(probe)) {
    throw std::invalid_argument("yard generator: the footprint table is not for maps of " +
                                std::to_string(options.resolution_m) + " m cells with origin (0, 0)");
  }
}

namespace {

/// Draws valid poses on one map.
class PoseSampler {
 public:
  PoseSampler(const runtime::PrimitiveSet& set, const CollisionChecker& checker, const YardOptions& opt, Rng& rng)
      : lat_(set.lattice()), checker_(checker), opt_(opt), rng_(rng) {
    straight_ = 0;
    for (std::size_t a = 1; a < lat_.alpha_e.size(); ++a) {
      if (std::abs(lat_.alpha_e[a]) < std::abs(lat_.alpha_e[straight_])) straight_ = static_cast<int>(a);
    }
  }
  int headingIndex(double theta) const {
    int best = 0;
    double bd = 1e300;
    for (std::size_t h = 0; h < lat_.heading_angles.size(); ++h) {
      const double d = std::abs(std::remainder(lat_.heading_angles[h] - theta, 2 * M_PI));
      if (d < bd) bd = d, best = static_cast<int>(h);
    }
    return best;
  }
  /// A valid state with the axle in `box` (m), heading `theta` (kNoHeading: any lattice heading), steering
  /// straight when `straight`, else any equilibrium; `reject(x, y)` excludes positions. False if none was
  /// found within the attempts.
  template <typename Reject>
  bool draw(const Box& box, double theta, bool straight, Reject reject, LatticeState& out) {
    const double r = lat_.resolution_m;
    const int nh = static_cast<int>(lat_.heading_angles.size()), na = static_cast<int>(lat_.alpha_e.size());
    const int ix0 = static_cast<int>(std::ceil(box.x0 / r)), ix1 = static_cast<int>(std::floor(box.x1 / r));
    const int iy0 = static_cast<int>(std::ceil(box.y0 / r)), iy1 = static_cast<int>(std::floor(box.y1 / r));
    if (ix1 < ix0 || iy1 < iy0) return false;
    for (int a = 0; a < opt_.pose_attempts; ++a) {
      LatticeState s;
      s.x = rng_.pick(ix0, ix1);
      s.y = rng_.pick(iy0, iy1);
      s.heading = static_cast<int16_t>(theta == kNoHeading ? rng_.pick(0, nh - 1) : headingIndex(theta));
      s.alpha = static_cast<int16_t>(straight ? straight_ : rng_.pick(0, na - 1));
      if (reject(s.x * r, s.y * r)) continue;
      if (checker_.stateFree(s)) {
        out = s;
        return true;
      }
    }
    return false;
  }
  /// The continuous pose of `s` (perturbed inside its lattice cell with off_lattice).
  ContinuousState pose(const LatticeState& s) {
    ContinuousState c = runtime::toContinuous(lat_, s);
    if (!opt_.off_lattice) return c;
    const double r = lat_.resolution_m;
    const int nh = static_cast<int>(lat_.heading_angles.size());
    c.x3 += rng_.range(-0.45, 0.45) * r;
    c.y3 += rng_.range(-0.45, 0.45) * r;
    c.theta3 += rng_.range(-0.45, 0.45) * (2 * M_PI / nh);
    double gap = 1e300;  // to the neighbouring equilibria
    for (std::size_t a = 0; a < lat_.alpha_e.size(); ++a) {
      if (static_cast<int>(a) != s.alpha) gap = std::min(gap, std::abs(lat_.alpha_e[a] - lat_.alpha_e[s.alpha]));
    }
    if (gap < 1e300) c.alpha_e += rng_.range(-0.45, 0.45) * gap;
    return c;
  }

 private:
  const schema::LatticeInfo& lat_;
  const CollisionChecker& checker_;
  const YardOptions& opt_;
  Rng& rng_;
  int straight_ = 0;
};

struct Layout {
  Canvas canvas;
  LatticeState start{}, goal{};
  bool ok = false;
};

auto noReject = [](double, double) { return false; };

/// Random rectangles, sides 2-20 m, until `frac` of the interior (inside the 1 m border) is covered.
void scatterRects(Canvas& cv, Rng& rng, double frac, double size, const std::vector<Box>& keep_out) {
  const double lo = 1.0, hi = size - 1.0;
  const std::size_t interior = static_cast<std::size_t>(std::lround((hi - lo) / cv.res)) *
                               static_cast<std::size_t>(std::lround((hi - lo) / cv.res));
  const std::size_t border = cv.occupiedCount();
  for (int guard = 0; guard < 100000; ++guard) {
    if (static_cast<double>(cv.occupiedCount() - border) >= frac * static_cast<double>(interior)) return;
    const double w = rng.range(2.0, 20.0), h = rng.range(2.0, 20.0);
    const double x0 = rng.range(lo, hi - w), y0 = rng.range(lo, hi - h);
    const Box b{x0, y0, x0 + w, y0 + h};
    bool clash = false;
    for (const Box& k : keep_out) clash |= b.x0 < k.x1 && k.x0 < b.x1 && b.y0 < k.y1 && k.y0 < b.y1;
    if (!clash) cv.rect(b.x0, b.y0, b.x1, b.y1);
  }
}

}  // namespace

YardInstance YardGenerator::make(YardClass cls, uint64_t seed) const {
  const double S = opt_.size_m;
  const double res = opt_.resolution_m;
  Rng rng(seed ^ (0xA5A5A5A5ULL * (static_cast<uint64_t>(cls) + 1)));
  for (int layout = 0; layout < 50; ++layout) {
    Canvas cv(S, res);
    cv.border(1.0);
    // Each class: obstacles, then the start region / goal region and their headings.
    Box start_box{2, 2, S - 2, S - 2}, goal_box{2, 2, S - 2, S - 2};
    double start_theta = kNoHeading, goal_theta = kNoHeading;
    bool start_straight = false, goal_straight = false;
    double min_sep = 0.0;
    std::function<bool(double, double)> start_reject = noReject, goal_reject = noReject;
    bool unreachable = false;
    switch (cls) {
      case YardClass::kRect5:
      case YardClass::kRect10:
      case YardClass::kRect20: {
        const double frac = cls == YardClass::kRect5 ? 0.05 : cls == YardClass::kRect10 ? 0.10 : 0.20;
        scatterRects(cv, rng, frac, S, {});
        min_sep = opt_.min_separation_m;
        break;
      }
      case YardClass::kTrailerYard: {
        // Dock building along the top, its face at y = face; bays every `pitch` m along it, a share of
        // them taken by trailers (2.6 m x 14 m, perpendicular to the face). Below: 1-2 double rows of
        // perpendicular-parked trailers with aisles of >= 30 m.
        const double face = S - rng.range(15.0, 25.0);
        cv.rect(0, face, S, S);
        const double pitch = rng.range(4.5, 5.5);
        std::vector<double> free_bays;
        for (double cx = 12.0; cx + 12.0 < S; cx += pitch) {
          if (rng.chance(0.6)) {
            const double gap = rng.range(0.3, 0.8);
            cv.rect(cx - 1.3, face - gap - 14.0, cx + 1.3, face - gap);
          } else {
            free_bays.push_back(cx);
          }
        }
        const int rows = rng.pick(1, 2);
        double y = rng.range(8.0, 20.0);
        for (int r = 0; r < rows; ++r) {
          const double depth = 14.0, rx0 = rng.range(15.0, 30.0), rx1 = S - rng.range(15.0, 30.0);
          const double rp = rng.range(3.6, 4.6), occ = rng.range(0.5, 0.9);
          for (int side = 0; side < 2; ++side) {
            const double y0 = y + side * depth;
            for (double cx = rx0; cx + 1.3 < rx1; cx += rp) {
              if (rng.chance(occ)) cv.rect(cx - 1.3, y0 + 0.2, cx + 1.3, y0 + depth - 0.2);
            }
          }
          y += 2 * depth + rng.range(30.0, 36.0);
          if (y + 2 * depth > face - 14.0 - 34.0) break;
        }
        if (free_bays.empty()) continue;
        const double cx = free_bays[static_cast<std::size_t>(rng.pick(0, static_cast<int>(free_bays.size()) - 1))];
        // Reverse-in goal: the trailer's rear (1.5 m behind the axle) 0.5-1.5 m off the dock face,
        // heading away from it.
        const double gy = face - 1.5 - rng.range(0.5, 1.5);
        goal_box = {cx - 0.3, gy - 0.3, cx + 0.3, gy + 0.3};
        goal_theta = -M_PI / 2;
        goal_straight = true;
        start_box = {2, 2, S - 2, face - 20.0};
        break;
      }
      case YardClass::kCorridor: {
        // Everything walled but a corridor of width W along x; walls from alternating sides reach
        // 40-55 % across it every 28-40 m.
        const double W = rng.range(16.0, 20.0), yc = S / 2;
        cv.rect(0, 0, S, yc - W / 2);
        cv.rect(0, yc + W / 2, S, S);
        int side = rng.pick(0, 1);
        for (double x = rng.range(30.0, 40.0); x < S - 35.0; x += rng.range(28.0, 40.0)) {
          const double reach = rng.range(0.40, 0.55) * W, t = rng.range(1.0, 2.0);
          if (side == 0) cv.rect(x, yc - W / 2 - 1, x + t, yc - W / 2 + reach);
          else cv.rect(x, yc + W / 2 - reach, x + t, yc + W / 2 + 1);
          side = 1 - side;
        }
        start_box = {6, yc - 2.5, 22, yc + 2.5};
        start_theta = 0.0;
        start_straight = true;
        goal_box = {S - 22, yc - 2.5, S - 6, yc + 2.5};
        goal_theta = rng.chance(0.5) ? 0.0 : M_PI;
        goal_straight = true;
        break;
      }
      case YardClass::kGates: {
        // 1-3 walls across the map (along y), each with one gate 4-6 m wide; sparse clutter (3 %) away
        // from the walls.
        const int walls = rng.pick(1, 3);
        std::vector<Box> keep_out;
        double first = S, last = 0;
        for (int k = 0; k < walls; ++k) {
          const double x = S * (k + 1) / (walls + 1) + rng.range(-8.0, 8.0), t = rng.range(1.0, 2.0);
          const double g = rng.range(4.0, 6.0), gy = rng.range(20.0, S - 20.0 - g);
          cv.rect(x, 0, x + t, gy);
          cv.rect(x, gy + g, x + t, S);
          keep_out.push_back({x - 15, 0, x + t + 15, S});
          first = std::min(first, x);
          last = std::max(last, x + t);
        }
        scatterRects(cv, rng, 0.03, S, keep_out);
        start_box = {2, 2, first - 15, S - 2};
        goal_box = {last + 15, 2, S - 2, S - 2};
        break;
      }
      case YardClass::kUnreachable: {
        // A room (1 m walls, inside 30-45 m x 14-20 m) holding the goal; closed, or with one opening of
        // 0.5-2.2 m (narrower than the 2.6 m trailer): only cells entirely inside the opening's width are
        // cleared, through the whole wall; 5 % clutter outside it.
        const double w = rng.range(30.0, 45.0), h = rng.range(14.0, 20.0);
        const double x0 = rng.range(10.0, S - 10.0 - w - 2), y0 = rng.range(10.0, S - 10.0 - h - 2);
        const Box room{x0, y0, x0 + w + 2, y0 + h + 2};  // outer
        scatterRects(cv, rng, 0.05, S, {{room.x0 - 3, room.y0 - 3, room.x1 + 3, room.y1 + 3}});
        cv.rect(room.x0, room.y0, room.x1, room.y1);
        cv.clearInside(room.x0 + 1, room.y0 + 1, room.x1 - 1, room.y1 - 1);
        if (rng.chance(0.5)) {
          const double g = rng.range(0.5, 2.2);
          switch (rng.pick(0, 3)) {
            case 0: { const double gx = rng.range(room.x0 + 3, room.x1 - 3 - g); cv.clearInside(gx, room.y0 - res, gx + g, room.y0 + 1 + res); break; }
            case 1: { const double gx = rng.range(room.x0 + 3, room.x1 - 3 - g); cv.clearInside(gx, room.y1 - 1 - res, gx + g, room.y1 + res); break; }
            case 2: { const double gy = rng.range(room.y0 + 3, room.y1 - 3 - g); cv.clearInside(room.x0 - res, gy, room.x0 + 1 + res, gy + g); break; }
            default: { const double gy = rng.range(room.y0 + 3, room.y1 - 3 - g); cv.clearInside(room.x1 - 1 - res, gy, room.x1 + res, gy + g); break; }
          }
        }
        goal_box = {room.x0 + 1, room.y0 + 1, room.x1 - 1, room.y1 - 1};
        start_reject = [room](double x, double y) { return x > room.x0 - 2 && x < room.x1 + 2 && y > room.y0 - 2 && y < room.y1 + 2; };
        unreachable = true;
        break;
      }
    }
    OccupancyGrid grid(cv.n, cv.n, res, 0.0, 0.0, cv.cells);
    const CollisionChecker checker(*fp_, grid);
    PoseSampler ps(*set_, checker, opt_, rng);
    LatticeState start, goal;
    if (!ps.draw(goal_box, goal_theta, goal_straight, goal_reject, goal)) continue;
    const double r = set_->lattice().resolution_m;
    auto far_enough = [&](double x, double y) {
      return start_reject(x, y) || std::hypot(x - goal.x * r, y - goal.y * r) < min_sep;
    };
    if (!ps.draw(start_box, start_theta, start_straight, far_enough, start)) continue;
    YardInstance y;
    y.cls = cls;
    y.seed = seed;
    y.name = std::string(toString(cls)) + "_" + std::to_string(seed);
    y.occupied_fraction = cv.fraction();
    y.start = ps.pose(start);
    y.goal = ps.pose(goal);
    y.unreachable_by_construction = unreachable;
    y.grid = std::move(grid);
    return y;
  }
  throw std::runtime_error(std::string("yard generator: no valid layout for class ") + toString(cls) + ", seed " +
                           std::to_string(seed) + " in 50 tries");
}

namespace {
std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
}  // namespace

std::string writeYard(const YardInstance& y, const std::string& dir) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const OccupancyGrid& g = y.grid;
  std::string pgm = "P5\n# " + y.name + " (g2t bench/yards)\n" + std::to_string(g.width()) + " " +
                    std::to_string(g.height()) + "\n255\n";
  const std::size_t header = pgm.size();
  pgm.resize(header + static_cast<std::size_t>(g.width()) * g.height());
  for (int row = 0; row < g.height(); ++row) {  // image row 0 is the top (largest y)
    const int iy = g.height() - 1 - row;
    for (int ix = 0; ix < g.width(); ++ix) {
      pgm[header + static_cast<std::size_t>(row) * g.width() + ix] =
          static_cast<char>(g.occupied(ix, iy) ? 0 : 254);
    }
  }
  common::writeFileAtomically((fs::path(dir) / (y.name + ".pgm")).string(), pgm);
  std::ostringstream map;
  map << "image: " << y.name << ".pgm\nresolution: " << num(g.resolution()) << "\norigin: [" << num(g.originX())
      << ", " << num(g.originY()) << ", 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  common::writeFileAtomically((fs::path(dir) / (y.name + ".yaml")).string(), map.str());
  auto pose = [](const ContinuousState& c) {
    return "{x: " + num(c.x3) + ", y: " + num(c.y3) + ", heading: " + num(c.theta3) + ", steering: " + num(c.alpha_e) + "}";
  };
  std::ostringstream sc;
  sc << "name: " << y.name << "\ndescription: >-\n  Generated by bench/yards (class " << toString(y.cls) << ", seed "
     << y.seed << ", " << num(std::round(y.occupied_fraction * 1e4) / 100) << " % of the map occupied"
     << (y.unreachable_by_construction ? ", goal unreachable by construction" : "") << ").\nmap: " << y.name
     << ".yaml\nstart: " << pose(y.start) << "\ngoal: " << pose(y.goal) << "\n";
  const std::string path = (fs::path(dir) / (y.name + ".scenario.yaml")).string();
  common::writeFileAtomically(path, sc.str());
  return path;
}

}  // namespace g2t::yards
