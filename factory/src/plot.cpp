// The `plot` picture: trailer-axle paths of the primitives from one start state. See inspect.hpp.

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "g2t/factory/inspect.hpp"
#include "g2t/factory/text_file.hpp"

namespace g2t::factory {

void writePrimitivesSvg(const schema::Library& lib, int heading, int alpha, const std::string& path) {
  const auto& lat = lib.lattice;
  if (heading < 0 || heading >= lat.headingCount()) {
    throw std::invalid_argument("heading index " + std::to_string(heading) + ": must be in [0, " + std::to_string(lat.headingCount()) + ")");
  }
  if (alpha < 0 || alpha >= lat.alphaCount()) {
    throw std::invalid_argument("steering index " + std::to_string(alpha) + ": must be in [0, " + std::to_string(lat.alphaCount()) + ")");
  }
  double lo_x = -1, hi_x = 1, lo_y = -1, hi_y = 1;
  std::vector<const schema::Primitive*> chosen;
  for (const auto& p : lib.primitives) {
    if (p.start_heading != heading || p.start_alpha != alpha || p.reduced_away) continue;
    chosen.push_back(&p);
    for (std::size_t j = 0; j < p.samples(); ++j) {
      lo_x = std::min(lo_x, p.state(j, 0));
      hi_x = std::max(hi_x, p.state(j, 0));
      lo_y = std::min(lo_y, p.state(j, 1));
      hi_y = std::max(hi_y, p.state(j, 1));
    }
  }
  const double margin = 3.0, scale = 12.0;  // px per metre
  lo_x = std::floor(lo_x - margin);
  lo_y = std::floor(lo_y - margin);
  hi_x = std::ceil(hi_x + margin);
  hi_y = std::ceil(hi_y + margin);
  const double W = (hi_x - lo_x) * scale, H = (hi_y - lo_y) * scale + 40;
  auto X = [&](double x) { return (x - lo_x) * scale; };
  auto Y = [&](double y) { return 40 + (hi_y - y) * scale; };
  std::ostringstream os;
  os.precision(6);
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << " " << H << "\">\n";
  os << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (double x = std::ceil(lo_x / 5) * 5; x <= hi_x; x += 5)
    os << "<line x1=\"" << X(x) << "\" y1=\"40\" x2=\"" << X(x) << "\" y2=\"" << H << "\" stroke=\"#ddd\" stroke-width=\"1\"/>\n";
  for (double y = std::ceil(lo_y / 5) * 5; y <= hi_y; y += 5)
    os << "<line x1=\"0\" y1=\"" << Y(y) << "\" x2=\"" << W << "\" y2=\"" << Y(y) << "\" stroke=\"#ddd\" stroke-width=\"1\"/>\n";
  int fwd = 0, bwd = 0;
  for (const auto* p : chosen) {
    const bool forward = p->direction == schema::Direction::kForward;
    (forward ? fwd : bwd)++;
    os << "<polyline fill=\"none\" stroke=\"" << (forward ? "#1f77b4" : "#d62728") << "\" stroke-width=\"1.5\" stroke-opacity=\"0.8\" points=\"";
    for (std::size_t j = 0; j < p->samples(); ++j) os << X(p->state(j, 0)) << "," << Y(p->state(j, 1)) << " ";
    os << "\"/>\n";
    const double ex = p->dx * lat.resolution_m, ey = p->dy * lat.resolution_m;
    os << "<circle cx=\"" << X(ex) << "\" cy=\"" << Y(ey) << "\" r=\"2\" fill=\"black\"/>\n";
  }
  os << "<circle cx=\"" << X(0) << "\" cy=\"" << Y(0) << "\" r=\"4\" fill=\"black\"/>\n";
  os << "<text x=\"8\" y=\"16\" font-family=\"sans-serif\" font-size=\"13\">start heading " << heading << " ("
     << lat.heading_angles[heading] << " rad), alpha_e " << lat.alpha_e[alpha] << " rad: " << fwd << " forward (blue), " << bwd
     << " backward (red); grid 5 m</text>\n";
  os << "<text x=\"8\" y=\"32\" font-family=\"sans-serif\" font-size=\"11\" fill=\"#555\">trailer rear-axle paths (x3, y3)</text>\n";
  os << "</svg>\n";
  writeTextFileAtomically(path, os.str());
}

}  // namespace g2t::factory
