#include "mimic/colour_calibration/colour_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mimic/hue.hpp"
#include "mimic/text_format.hpp"

namespace mimic::colour_calibration {

namespace {

std::string where(int camera, const MarkerModel& marker, int colour) {
  return "camera " + std::to_string(camera) + ": colour " + marker.colours[colour].name;
}

// One class's arc: the circular mean of its hues (the mean hue direction) and the arc of the
// samples within outlier_deg of it. Too few samples: the marker's default interval, as an arc.
ClassFit fit_class(const std::vector<double>& hues, const MarkerColour& colour,
                   const FitOptions& o) {
  ClassFit f;
  f.samples = static_cast<int>(hues.size());
  if (f.samples < o.min_samples) {
    f.lo_deg = wrap360_deg(colour.hue_min_deg);
    f.span_deg = wrap360_deg(colour.hue_max_deg - colour.hue_min_deg);
    f.mean_deg = wrap360_deg(f.lo_deg + 0.5 * f.span_deg);
    return f;
  }
  double sx = 0, sy = 0;
  for (double x : hues) {
    sx += std::cos(x * std::numbers::pi / 180.0);
    sy += std::sin(x * std::numbers::pi / 180.0);
  }
  f.mean_deg = wrap360_deg(std::atan2(sy, sx) * 180.0 / std::numbers::pi);
  double dmin = 0, dmax = 0;
  for (double x : hues) {
    const double d = signed_hue_diff_deg(x, f.mean_deg);
    if (std::fabs(d) > o.outlier_deg) {
      ++f.outliers;
      continue;
    }
    dmin = std::min(dmin, d);
    dmax = std::max(dmax, d);
  }
  f.lo_deg = wrap360_deg(f.mean_deg + dmin);
  f.span_deg = dmax - dmin;
  f.fitted = true;
  return f;
}

// The overlap of classes a and b, with how many samples of each fall into the other's arc.
Overlap overlap_of(int camera, int a, int b, const std::vector<ClassFit>& fits,
                   const std::vector<std::vector<double>>& by_colour, double overlap_deg) {
  Overlap x;
  x.camera = camera;
  x.a = a;
  x.b = b;
  x.overlap_deg = overlap_deg;
  x.a_total = static_cast<int>(by_colour[a].size());
  x.b_total = static_cast<int>(by_colour[b].size());
  for (double v : by_colour[a]) x.a_in_b += in_hue_arc(v, fits[b].lo_deg, fits[b].span_deg);
  for (double v : by_colour[b]) x.b_in_a += in_hue_arc(v, fits[a].lo_deg, fits[a].span_deg);
  return x;
}

// The ranges it names are those of the samples (the arcs that overlap) and the intervals written
// for the two classes (the table of the calibration), so that the two can be told apart.
std::string overlap_warning(const Overlap& x, const std::vector<ClassFit>& fits,
                            const std::vector<HueClass>& written, const MarkerModel& marker) {
  const std::string& na = marker.colours[x.a].name;
  const std::string& nb = marker.colours[x.b].name;
  auto range = [](const ClassFit& f) {
    std::string r = "[";  // appended piecewise: GCC 12 warns falsely on "[" + std::string
    r += fixed(f.lo_deg, 1);
    r += ", ";
    r += fixed(wrap360_deg(f.lo_deg + f.span_deg), 1);
    r += "]";
    return r;
  };
  auto interval = [](const HueClass& h) {
    std::string r = "[";
    r += fixed(h.hue_min_deg, 1);
    r += ", ";
    r += fixed(h.hue_max_deg, 1);
    r += "]";
    return r;
  };
  auto pct = [](int n, int d) { return d ? fixed(100.0 * n / d, 1) : std::string("0"); };
  return "camera " + std::to_string(x.camera) + ": the samples of " + na + " " + range(fits[x.a]) +
         " and of " + nb + " " + range(fits[x.b]) + " deg (written as " + na + " " +
         interval(written[size_t(x.a)]) + ", " + nb + " " + interval(written[size_t(x.b)]) +
         ") overlap over " + fixed(x.overlap_deg, 1) + " deg: " + std::to_string(x.a_in_b) + " " +
         na + " samples (" + pct(x.a_in_b, x.a_total) + " %) lie in " + nb + "'s range, " +
         std::to_string(x.b_in_a) + " " + nb + " samples (" + pct(x.b_in_a, x.b_total) + " %) in " +
         na + "'s; in the overlap the nearest class centre wins (thesis Fig. 5.9)";
}

// Class c's interval: its arc grown by the margin, at most half-way to the nearest other arc on
// each side, and not at all towards a class it overlaps. An unfitted class keeps the default.
HueClass grown_class(int c, const std::vector<ClassFit>& fits, const MarkerModel& marker,
                     const FitOptions& o) {
  const auto& f = fits[c];
  const auto& colour = marker.colours[c];
  if (!f.fitted) return {colour.name, colour.hue_min_deg, colour.hue_max_deg};
  double gap_hi = 360.0 - f.span_deg, gap_lo = 360.0 - f.span_deg;
  for (int k = 0; k < static_cast<int>(fits.size()); ++k) {
    if (k == c) continue;
    const auto& g = fits[k];
    if (hue_arc_overlap_deg(f.lo_deg, f.span_deg, g.lo_deg, g.span_deg) > 0) {
      const bool above = signed_hue_diff_deg(g.mean_deg, f.mean_deg) > 0;
      (above ? gap_hi : gap_lo) = 0;
      continue;
    }
    gap_hi = std::min(gap_hi, wrap360_deg(g.lo_deg - (f.lo_deg + f.span_deg)));
    gap_lo = std::min(gap_lo, wrap360_deg(f.lo_deg - (g.lo_deg + g.span_deg)));
  }
  // 1e-6 deg always, so that the extreme samples stay inside despite rounding.
  const double grow_lo = std::min(o.margin_deg, 0.5 * gap_lo) + 1e-6;
  const double grow_hi = std::min(o.margin_deg, 0.5 * gap_hi) + 1e-6;
  return {colour.name, wrap360_deg(f.lo_deg - grow_lo),
          wrap360_deg(f.lo_deg + f.span_deg + grow_hi)};
}

}  // namespace

Result fit(const std::vector<HueSample>& samples, int camera_count, const MarkerModel& marker,
           const FitOptions& o) {
  const int nc = static_cast<int>(marker.colours.size());
  Result r;
  r.classes.resize(camera_count);
  r.fits.resize(camera_count);
  for (int cam = 0; cam < camera_count; ++cam) {
    std::vector<std::vector<double>> by_colour(nc);
    for (const auto& s : samples)
      if (s.camera == cam && s.colour >= 0 && s.colour < nc && std::isfinite(s.hue_deg))
        by_colour[s.colour].push_back(s.hue_deg);
    auto& fits = r.fits[cam];
    for (int c = 0; c < nc; ++c) {
      fits.push_back(fit_class(by_colour[c], marker.colours[c], o));
      fits.back().colour = c;
      const ClassFit& f = fits.back();
      if (!f.fitted)
        r.warnings.push_back(where(cam, marker, c) + " has " + std::to_string(f.samples) +
                             " samples (fewer than " + std::to_string(o.min_samples) +
                             "); its default interval is kept");
      else if (f.outliers > 0)
        r.warnings.push_back(where(cam, marker, c) + ": " + std::to_string(f.outliers) + " of " +
                             std::to_string(f.samples) + " samples more than " +
                             fixed(o.outlier_deg, 1) + " deg from the class mean were left out");
    }
    for (int a = 0; a < nc; ++a)
      for (int b = a + 1; b < nc; ++b) {
        const double ov =
            hue_arc_overlap_deg(fits[a].lo_deg, fits[a].span_deg, fits[b].lo_deg, fits[b].span_deg);
        if (ov <= 0) continue;
        r.overlaps.push_back(overlap_of(cam, a, b, fits, by_colour, ov));
      }
    for (int c = 0; c < nc; ++c) r.classes[cam].push_back(grown_class(c, fits, marker, o));
    for (const auto& x : r.overlaps)
      if (x.camera == cam) r.warnings.push_back(overlap_warning(x, fits, r.classes[cam], marker));
  }
  return r;
}

LabelledSamples label_samples(const std::vector<TimedHue>& hues, std::vector<IoEvent> events,
                              int colour_count) {
  std::sort(events.begin(), events.end(),
            [](const IoEvent& a, const IoEvent& b) { return a.t_s < b.t_s; });
  LabelledSamples out;
  for (const auto& h : hues) {
    auto it = std::upper_bound(events.begin(), events.end(), h.t_s + 1e-9,
                               [](double t, const IoEvent& e) { return t < e.t_s; });
    if (it == events.begin()) continue;  // nothing said yet
    const int colour = static_cast<int>(std::lround(std::prev(it)->value));
    if (colour < 0 || colour >= colour_count) continue;  // all lit, or unknown
    out.samples.push_back({h.camera, colour, h.hue_deg});
    out.t_s.push_back(h.t_s);
  }
  return out;
}

std::string samples_csv(const LabelledSamples& labelled, const MarkerModel& marker) {
  std::string text = "camera,colour,hue_deg,t_s\n";
  for (size_t i = 0; i < labelled.samples.size(); ++i) {
    const HueSample& s = labelled.samples[i];
    text += strformat("%d,%s,%.3f,%.4f\n", s.camera, marker.colours[s.colour].name.c_str(),
                      s.hue_deg, labelled.t_s[i]);
  }
  return text;
}

}  // namespace mimic::colour_calibration
