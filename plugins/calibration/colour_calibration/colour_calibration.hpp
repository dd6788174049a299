// Colour calibration (thesis §5.2.2.1, Fig. 5.9): hue samples collected per camera while one
// colour at a time is lit; per camera, each colour class becomes the hue interval its samples
// span (plus a margin that never reaches into another class's samples). Classes whose sample
// ranges intersect (yellow and red: a yellow LED's red chip dominates in some poses) are reported
// as overlaps, with how many samples fall into the other class, and written as fitted: the
// classifier then picks the class with the nearest centre (led_blobs::classify_hue).
#pragma once

#include <string>
#include <vector>

#include "mimic/marker_model.hpp"
#include "mimic/rig_calibration.hpp"

namespace mimic::colour_calibration {

struct HueSample {
  int camera = 0;
  int colour = 0;  // index into MarkerModel::colours: the colour lit when the sample was taken
  double hue_deg = 0.0;
};

struct FitOptions {
  double margin_deg = 10.0;   // grown on each side, at most half-way to the next class
  double outlier_deg = 90.0;  // samples farther than this from their class's circular mean
  int min_samples = 20;       // fewer: the marker's default interval is kept, with a warning
};

struct ClassFit {
  int colour = 0;
  int samples = 0, outliers = 0;
  double mean_deg = 0.0;
  double lo_deg = 0.0, span_deg = 0.0;  // the samples' arc: [lo, lo + span] (may wrap)
  bool fitted = false;                  // false: too few samples, default kept
};

struct Overlap {
  int camera = 0;
  int a = 0, b = 0;            // colour indices
  double overlap_deg = 0.0;    // length of the intersection of the two sample arcs
  int a_in_b = 0, b_in_a = 0;  // samples of one class inside the other's arc
  int a_total = 0, b_total = 0;
};

struct Result {
  std::vector<std::vector<HueClass>> classes;  // per camera, in the marker's colour order
  std::vector<std::vector<ClassFit>> fits;     // per camera, per colour
  std::vector<Overlap> overlaps;
  std::vector<std::string> warnings;  // overlaps and missing colours, one sentence each
};

Result fit(const std::vector<HueSample>& samples, int camera_count, const MarkerModel& marker,
           const FitOptions& options = {});

// Circular helpers (degrees): x mod 360 in [0, 360); signed difference a - b in (-180, 180].
double wrap360(double x);
double signed_diff(double a, double b);
// Length of the intersection of arcs [a_lo, a_lo + a_span] and [b_lo, b_lo + b_span].
double arc_overlap(double a_lo, double a_span, double b_lo, double b_span);
bool in_arc(double x, double lo, double span);

}  // namespace mimic::colour_calibration
