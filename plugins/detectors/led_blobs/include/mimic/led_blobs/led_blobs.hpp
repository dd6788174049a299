// LED cluster detection on one image (thesis §4.3.1.2–4.3.1.3): per-channel thresholds, brightness
// from the active channels, single-pass run-length clustering (union-find over runs) with area
// limits, intensity-weighted sub-pixel centroid, mean hue by eq. 4.4 and classification into the
// marker's colour classes. Plain data in, plain data out. The hue-interval arithmetic is core's
// (mimic/hue.hpp).
//
// Pixel formats:
//  - rgb8 / bgr8: one pixel = one RGB sample.
//  - bayer_rggb8: the raw mosaic, never debayered. Each 2x2 cell (R G / G B) is one RGB sample for
//    thresholding, connectivity and hue; the centroid is taken at full resolution from the mosaic
//    values, each multiplied by its channel's gain (4 for R and B, 2 for G: the inverse of the
//    channel's sampling density) so that a cluster's intensity matches the RGB one and the centroid
//    weights every channel by its true share of the light (unbiased for any colour).
//  - mono8: one channel, threshold_r applies, hue is undefined (colour unknown).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mimic/hue.hpp"
#include "mimic/marker_model.hpp"
#include "mimic/packets/blobs.hpp"
#include "mimic/packets/frames.hpp"
#include "mimic/rig_calibration.hpp"

namespace mimic::led_blobs {

struct DetectorParams {
  // A channel is active in a pixel when its value >= its threshold; a pixel (Bayer: a 2x2 cell)
  // belongs to a cluster when any channel is active (thesis §4.3.1.3: "thresholding each component
  // then computes brightness from the active ones").
  // 12 DN: 7 read-noise sigmas above the synthetic rig's black level (3 DN), low enough to keep
  // LEDs seen at 80-85 deg (peaks of 25-50 DN) for recall >= 99.9 %.
  int threshold_r = 12, threshold_g = 12, threshold_b = 12;  // DN
  // Cluster footprint limits (RGB: pixels; Bayer: 4 px per 2x2 cell).
  int min_area_px = 4;
  int max_area_px = 2500;  // larger are not LEDs (lamps, reflections)
  // A cluster with a single pixel above threshold (Bayer: a single mosaic pixel) is a hot pixel
  // or a speck unless its same-channel neighbours (1 px away in RGB, 2 px in the mosaic) hold, on
  // average, at least this share of its value: a real spot, even one that lights a single R pixel
  // of the mosaic (sigma = 1 px), spreads light onto them; a hot pixel does not.
  double hot_pixel_ratio = 0.08;
  // Clusters whose bounding box is longer than max_elongation x its width are not LED spots
  // (a fluorescent tube seen edge-on); 0 disables the test.
  double max_elongation = 3.0;
  // Clusters covering less than this share of their bounding box are not spots either (a lamp
  // streak seen diagonally has a square box but fills a fifth of it); 0 disables the test.
  double min_fill = 0.4;
  // Cap on provisional clusters per image (each starts as one run of bright pixels that touches
  // nothing in the row above). When hit, the image is abandoned at once with a status: this
  // bounds time and memory on noise frames (thousands of specks). Documented in the stage spec.
  int max_clusters = 4096;
  // Share of bright pixels above which the frame is reported as saturated / flooded and no blobs
  // are returned (an all-white frame, a camera looking into a lamp).
  double max_bright_fraction = 0.05;
  // A cluster whose colour saturation (chroma of eq. 4.4 over its largest channel, 1 for a pure
  // primary, 0 for white) is below this is white light (a lamp, a saturated core): colour unknown.
  double min_saturation = 0.15;
  // Sub-pixel refinement (a second, local pass per accepted cluster): an iterated
  // Gaussian-windowed centroid of the cluster's active channels, window sigma in pixels, centred
  // on the estimate. The thresholded centroid of pass 1 is biased on coarse sampling (the R and B
  // pixels of a Bayer mosaic are 2 px apart: 0.2 px RMS on a sigma = 1 px spot) because its
  // weights stop at the threshold; the window reaches below it. Pixels above threshold outside
  // the cluster's own box (a neighbouring LED) are left out. 0 = pass-1 centroid only.
  double window_sigma_px = 2.0;  // 0.3 .. 10
  int window_iterations = 8;
};

// One colour class as an interval of hue (degrees, may wrap through 0: min 340, max 20).
struct HueInterval {
  int colour = kUnknownColour;  // index into MarkerModel::colours
  double min_deg = 0.0, max_deg = 0.0;
};

// The class of a hue: the interval containing it; where intervals overlap (yellow and red after a
// colour calibration, thesis Fig. 5.9) the one whose centre is nearest. kUnknownColour when none
// contains it (the grey zones of thesis Fig. 4.9).
int classify_hue(double hue_deg, const std::vector<HueInterval>& classes);
// Saturation of a summed RGB sample: sqrt(alpha^2 + beta^2) / max(R, G, B), in [0, 1].
double saturation(double r, double g, double b);

// The colour classes of camera `camera`: the rig calibration's hue_classes for it when present
// (thesis §5.2.2.1: per-camera intervals from the colour calibration), else the marker's default
// intervals. Throws std::runtime_error when a class names a colour the marker does not have.
std::vector<HueInterval> classes_for_camera(const MarkerModel& marker, const RigCalibration* rig,
                                            int camera);

// Eq. 4.4: alpha = (2R - G - B) / 2, beta = sqrt(3)/2 (G - B), H = atan2(beta, alpha), in [0, 360).
double hue_deg(double r, double g, double b);

// Reusable scratch space so that detection allocates nothing per frame once warmed up.
struct Workspace {
  struct Run {
    int x0, x1;  // inclusive, in sample units (pixels, or Bayer cells)
    int label;
  };
  struct Stats {
    double w = 0, wx = 0, wy = 0;  // centroid weights (pixel coordinates)
    double intensity = 0;          // summed brightness of the active channels
    double r = 0, g = 0, b = 0;    // summed raw channel values, for the hue
    int samples = 0;               // pixels (RGB) or cells (Bayer)
    int lit = 0;                   // pixels (Bayer: mosaic pixels) above their threshold
    int peak = 0;
    int active = 0;  // channels active anywhere in the cluster: 1 R, 2 G, 4 B
    int x0 = 1 << 30, x1 = -1, y0 = 1 << 30, y1 = -1;  // bounding box in samples
  };
  std::vector<Run> prev, cur;
  std::vector<int> parent;
  std::vector<Stats> stats;
};

// Detects the clusters of one image. Never throws on bad images: a zero-size image, a buffer
// smaller than its stride says, a flooded frame or a hit cap gives ok = false and a status that
// says what happened. Time is one pass over the image plus O(runs).
CameraBlobs detect(const Image& image, const DetectorParams& params,
                   const std::vector<HueInterval>& classes, Workspace& ws);

// Same, with a fresh workspace.
CameraBlobs detect(const Image& image, const DetectorParams& params,
                   const std::vector<HueInterval>& classes);

}  // namespace mimic::led_blobs
