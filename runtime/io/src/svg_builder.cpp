/// @file svg_builder.cpp
#include "svg_builder.hpp"

#include <cmath>
#include <cstdio>

namespace g2t::io::detail {

std::string fmt(double v) {
  if (!std::isfinite(v)) return "0";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  std::string s(buf);
  if (s == "-0.00") s = "0.00";
  return s;
}

std::string xmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // Control characters other than tab/newline are not allowed in XML 1.0.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n') out += ' ';
        else out += c;
    }
  }
  return out;
}

SvgBuilder::SvgBuilder(double w, double h) {
  out_ << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << fmt(w) << "\" height=\"" << fmt(h)
       << "\" viewBox=\"0 0 " << fmt(w) << ' ' << fmt(h)
       << "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n";
}

void SvgBuilder::rect(double x, double y, double w, double h, const std::string& attrs) {
  out_ << "<rect x=\"" << fmt(x) << "\" y=\"" << fmt(y) << "\" width=\"" << fmt(w) << "\" height=\"" << fmt(h) << '"'
       << (attrs.empty() ? "" : " ") << attrs << "/>\n";
}

void SvgBuilder::line(double x1, double y1, double x2, double y2, const std::string& attrs) {
  out_ << "<line x1=\"" << fmt(x1) << "\" y1=\"" << fmt(y1) << "\" x2=\"" << fmt(x2) << "\" y2=\"" << fmt(y2) << "\" "
       << attrs << "/>\n";
}

void SvgBuilder::circle(double cx, double cy, double r, const std::string& attrs) {
  out_ << "<circle cx=\"" << fmt(cx) << "\" cy=\"" << fmt(cy) << "\" r=\"" << fmt(r) << "\" " << attrs << "/>\n";
}

namespace {
void points(std::ostringstream& out, const std::vector<std::pair<double, double>>& pts) {
  out << "points=\"";
  for (std::size_t i = 0; i < pts.size(); ++i) out << (i ? " " : "") << fmt(pts[i].first) << ',' << fmt(pts[i].second);
  out << '"';
}
}  // namespace

void SvgBuilder::polyline(const std::vector<std::pair<double, double>>& pts, const std::string& attrs) {
  out_ << "<polyline ";
  points(out_, pts);
  out_ << ' ' << attrs << "/>\n";
}

void SvgBuilder::polygon(const std::vector<std::pair<double, double>>& pts, const std::string& attrs) {
  out_ << "<polygon ";
  points(out_, pts);
  out_ << ' ' << attrs << "/>\n";
}

void SvgBuilder::text(double x, double y, const std::string& content, const std::string& attrs) {
  out_ << "<text x=\"" << fmt(x) << "\" y=\"" << fmt(y) << "\" " << attrs << '>' << xmlEscape(content) << "</text>\n";
}

void SvgBuilder::open(const std::string& tag_with_attrs) { out_ << '<' << tag_with_attrs << ">\n"; }
void SvgBuilder::close(const std::string& tag) { out_ << "</" << tag << ">\n"; }

void SvgBuilder::comment(const std::string& c) {
  std::string safe = c;
  for (std::size_t p; (p = safe.find("--")) != std::string::npos;) safe.replace(p, 2, "- ");
  out_ << "<!-- " << safe << " -->\n";
}

std::string SvgBuilder::finish() {
  out_ << "</svg>\n";
  return out_.str();
}

}  // namespace g2t::io::detail
