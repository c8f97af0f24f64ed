#pragma once
/// @file svg_builder.hpp
/// (private) Minimal SVG text emitter and the world-to-picture transform of the plan drawings.
/// World: metres, y up. Picture: pixels, y down.

#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace g2t::io::detail {

/// Maps the world rectangle [x0, x0 + width_m] x [y0, y0 + height_m] to pixels at `scale` px/m with the
/// world's top-left corner at picture (left, top). Flips y.
struct SvgFrame {
  double x0 = 0.0, y0 = 0.0, width_m = 0.0, height_m = 0.0;
  double scale = 1.0;            ///< px per metre
  double left = 0.0, top = 0.0;  ///< px
  double px(double x) const { return left + (x - x0) * scale; }
  double py(double y) const { return top + (y0 + height_m - y) * scale; }
};

/// "12.35": fixed two decimals, enough for pixels.
std::string fmt(double v);
/// Escapes &, <, >, " and ' for XML text and attributes.
std::string xmlEscape(const std::string& s);

class SvgBuilder {
 public:
  SvgBuilder(double width_px, double height_px);
  /// `attrs` is appended verbatim inside the element, e.g. R"(fill="none" stroke="#000")".
  void rect(double x, double y, double w, double h, const std::string& attrs);
  void line(double x1, double y1, double x2, double y2, const std::string& attrs);
  void circle(double cx, double cy, double r, const std::string& attrs);
  void polyline(const std::vector<std::pair<double, double>>& pts, const std::string& attrs);
  void polygon(const std::vector<std::pair<double, double>>& pts, const std::string& attrs);
  /// `content` is escaped.
  void text(double x, double y, const std::string& content, const std::string& attrs);
  void open(const std::string& tag_with_attrs);  ///< e.g. R"(g fill="red")"
  void close(const std::string& tag);
  void comment(const std::string& c);
  /// Closes the root element and returns the document.
  std::string finish();

 private:
  std::ostringstream out_;
};

}  // namespace g2t::io::detail
