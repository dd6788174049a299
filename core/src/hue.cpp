#include "mimic/hue.hpp"

#include <algorithm>
#include <cmath>

namespace mimic {

double wrap360_deg(double x) {
  x = std::fmod(x, 360.0);
  if (x < 0) x += 360.0;
  return x >= 360.0 ? x - 360.0 : x;  // a tiny negative x rounds to 360 above
}

double signed_hue_diff_deg(double a, double b) {
  const double d = wrap360_deg(a - b);
  return d > 180.0 ? d - 360.0 : d;
}

double hue_distance_deg(double a, double b) {
  const double d = std::fmod(std::fabs(a - b), 360.0);
  return d > 180.0 ? 360.0 - d : d;
}

bool hue_in_interval(double hue, double min_deg, double max_deg) {
  const double h = wrap360_deg(hue), lo = wrap360_deg(min_deg), hi = wrap360_deg(max_deg);
  return lo <= hi ? (h >= lo && h <= hi) : (h >= lo || h <= hi);
}

double hue_interval_centre_deg(double min_deg, double max_deg) {
  return wrap360_deg(min_deg + 0.5 * wrap360_deg(max_deg - min_deg));
}

bool in_hue_arc(double x, double lo, double span) { return wrap360_deg(x - lo) <= span; }

double hue_arc_overlap_deg(double a_lo, double a_span, double b_lo, double b_span) {
  // b relative to a's start; b may also cover a's start through the wrap.
  const double bs = wrap360_deg(b_lo - a_lo), be = bs + b_span;
  double o = std::max(0.0, std::min(a_span, be) - std::max(0.0, bs));
  o += std::max(0.0, std::min(a_span, be - 360.0) - std::max(0.0, bs - 360.0));
  return std::min(o, std::min(a_span, b_span));
}

}  // namespace mimic
