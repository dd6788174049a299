// Colour calibration (thesis §5.2.2.1, Fig. 5.9): hue samples collected per camera while one
// colour at a time is lit; per camera, each colour class becomes the hue interval its samples
// span (plus a margin that never reaches into another class's samples). Classes whose sample
// ranges intersect (yellow and red: a yellow LED's red chip dominates in some poses) are reported
// as overlaps, with how many samples fall into the other class, and written as fitted: the
// classifier then picks the class with the nearest centre (led_blobs::classify_hue). The circular
// arithmetic is core's (mimic/hue.hpp).
#pragma once

#include <string>
#include <vector>

#include "mimic/marker_model.hpp"
#include "mimic/packets/io_event.hpp"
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

// A blob's hue as collected, before it is known which colour was lit.
struct TimedHue {
  double t_s = 0.0;
  int camera = 0;
  double hue_deg = 0.0;
};

// The samples that could be given a colour, with their times (same order).
struct LabelledSamples {
  std::vector<HueSample> samples;
  std::vector<double> t_s;
};

// Gives each hue the colour lit at its time: the value of the last `events` entry at or before it
// (1e-9 s tolerance), rounded to a colour index. Hues before the first event, and those lit with
// a value outside [0, colour_count) ("all lit", unknown), are left out. `events` need not be
// sorted.
LabelledSamples label_samples(const std::vector<TimedHue>& hues, std::vector<IoEvent> events,
                              int colour_count);

// The samples as CSV: header `camera,colour,hue_deg,t_s`, colour by name, hue to 0.001 deg.
std::string samples_csv(const LabelledSamples& labelled, const MarkerModel& marker);

}  // namespace mimic::colour_calibration
