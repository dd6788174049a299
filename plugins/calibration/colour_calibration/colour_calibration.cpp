#include "colour_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace mimic::colour_calibration {

double wrap360(double x) {
  x = std::fmod(x, 360.0);
  if (x < 0) x += 360.0;
  return x >= 360.0 ? x - 360.0 : x;
}

double signed_diff(double a, double b) {
  double d = wrap360(a - b);
  return d > 180.0 ? d - 360.0 : d;
}

bool in_arc(double x, double lo, double span) { return wrap360(x - lo) <= span; }

double arc_overlap(double a_lo, double a_span, double b_lo, double b_span) {
  // b relative to a's start; b may also cover a's start through the wrap.
  const double bs = wrap360(b_lo - a_lo), be = bs + b_span;
  double o = std::max(0.0, std::min(a_span, be) - std::max(0.0, bs));
  o += std::max(0.0, std::min(a_span, be - 360.0) - std::max(0.0, bs - 360.0));
  return std::min(o, std::min(a_span, b_span));
}

namespace {
std::string fmt1(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}
}  // namespace

Result fit(const std::vector<HueSample>& samples, int camera_count, const MarkerModel& marker,
           const FitOptions& o) {
  const int nc = static_cast<int>(marker.colours.size());
  Result r;
  r.classes.resize(camera_count);
  r.fits.resize(camera_count);
  for (int cam = 0; cam < camera_count; ++cam) {
    auto& fits = r.fits[cam];
    fits.resize(nc);
    std::vector<std::vector<double>> by_colour(nc);
    for (const auto& s : samples)
      if (s.camera == cam && s.colour >= 0 && s.colour < nc && std::isfinite(s.hue_deg))
        by_colour[s.colour].push_back(s.hue_deg);
    for (int c = 0; c < nc; ++c) {
      auto& f = fits[c];
      f.colour = c;
      const auto& h = by_colour[c];
      f.samples = static_cast<int>(h.size());
      if (f.samples < o.min_samples) {
        // Too few to fit: keep the marker's default interval, as an arc.
        f.lo_deg = wrap360(marker.colours[c].hue_min_deg);
        f.span_deg = wrap360(marker.colours[c].hue_max_deg - marker.colours[c].hue_min_deg);
        f.mean_deg = wrap360(f.lo_deg + 0.5 * f.span_deg);
        r.warnings.push_back("camera " + std::to_string(cam) + ": colour " +
                             marker.colours[c].name + " has " + std::to_string(f.samples) +
                             " samples (fewer than " + std::to_string(o.min_samples) +
                             "); its default interval is kept");
        continue;
      }
      // Circular mean (the mean hue direction), then the arc of the samples around it.
      double sx = 0, sy = 0;
      for (double x : h) {
        sx += std::cos(x * std::numbers::pi / 180.0);
        sy += std::sin(x * std::numbers::pi / 180.0);
      }
      f.mean_deg = wrap360(std::atan2(sy, sx) * 180.0 / std::numbers::pi);
      double dmin = 0, dmax = 0;
      for (double x : h) {
        const double d = signed_diff(x, f.mean_deg);
        if (std::fabs(d) > o.outlier_deg) {
          ++f.outliers;
          continue;
        }
        dmin = std::min(dmin, d);
        dmax = std::max(dmax, d);
      }
      f.lo_deg = wrap360(f.mean_deg + dmin);
      f.span_deg = dmax - dmin;
      f.fitted = true;
      if (f.outliers > 0)
        r.warnings.push_back("camera " + std::to_string(cam) + ": colour " +
                             marker.colours[c].name + ": " + std::to_string(f.outliers) + " of " +
                             std::to_string(f.samples) + " samples more than " +
                             fmt1(o.outlier_deg) + " deg from the class mean were left out");
    }
    // Overlaps between the sample arcs, reported with how many samples cross.
    for (int a = 0; a < nc; ++a)
      for (int b = a + 1; b < nc; ++b) {
        const double ov =
            arc_overlap(fits[a].lo_deg, fits[a].span_deg, fits[b].lo_deg, fits[b].span_deg);
        if (ov <= 0) continue;
        Overlap x;
        x.camera = cam;
        x.a = a;
        x.b = b;
        x.overlap_deg = ov;
        x.a_total = static_cast<int>(by_colour[a].size());
        x.b_total = static_cast<int>(by_colour[b].size());
        for (double v : by_colour[a]) x.a_in_b += in_arc(v, fits[b].lo_deg, fits[b].span_deg);
        for (double v : by_colour[b]) x.b_in_a += in_arc(v, fits[a].lo_deg, fits[a].span_deg);
        r.overlaps.push_back(x);
        auto pct = [](int n, int d) { return d ? fmt1(100.0 * n / d) : std::string("0"); };
        r.warnings.push_back(
            "camera " + std::to_string(cam) + ": classes " + marker.colours[a].name + " [" +
            fmt1(fits[a].lo_deg) + ", " + fmt1(wrap360(fits[a].lo_deg + fits[a].span_deg)) +
            "] and " + marker.colours[b].name + " [" + fmt1(fits[b].lo_deg) + ", " +
            fmt1(wrap360(fits[b].lo_deg + fits[b].span_deg)) + "] overlap over " + fmt1(ov) +
            " deg: " + std::to_string(x.a_in_b) + " " + marker.colours[a].name + " samples (" +
            pct(x.a_in_b, x.a_total) + " %) lie in " + marker.colours[b].name + "'s range, " +
            std::to_string(x.b_in_a) + " " + marker.colours[b].name + " samples (" +
            pct(x.b_in_a, x.b_total) + " %) in " + marker.colours[a].name +
            "'s; in the overlap the nearest class centre wins (thesis Fig. 5.9)");
      }
    // Grow each arc by the margin, at most half-way to the nearest other arc on that side.
    for (int c = 0; c < nc; ++c) {
      const auto& f = fits[c];
      double gap_hi = 360.0 - f.span_deg, gap_lo = 360.0 - f.span_deg;
      for (int k = 0; k < nc; ++k) {
        if (k == c) continue;
        const auto& g = fits[k];
        if (arc_overlap(f.lo_deg, f.span_deg, g.lo_deg, g.span_deg) > 0) {
          // Overlapping classes get no margin towards each other: decide which side g is on.
          const bool above = signed_diff(g.mean_deg, f.mean_deg) > 0;
          (above ? gap_hi : gap_lo) = 0;
          continue;
        }
        gap_hi = std::min(gap_hi, wrap360(g.lo_deg - (f.lo_deg + f.span_deg)));
        gap_lo = std::min(gap_lo, wrap360(f.lo_deg - (g.lo_deg + g.span_deg)));
      }
      if (!f.fitted) {  // the marker's default, unchanged
        r.classes[cam].push_back(
            {marker.colours[c].name, marker.colours[c].hue_min_deg, marker.colours[c].hue_max_deg});
        continue;
      }
      // 1e-6 deg always, so that the extreme samples stay inside despite rounding.
      const double grow_lo = std::min(o.margin_deg, 0.5 * gap_lo) + 1e-6;
      const double grow_hi = std::min(o.margin_deg, 0.5 * gap_hi) + 1e-6;
      r.classes[cam].push_back({marker.colours[c].name, wrap360(f.lo_deg - grow_lo),
                                wrap360(f.lo_deg + f.span_deg + grow_hi)});
    }
  }
  return r;
}

}  // namespace mimic::colour_calibration
