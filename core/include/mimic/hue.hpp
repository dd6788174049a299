// Hue arithmetic on the colour circle (degrees), shared by the detector's classifier (thesis
// §4.3.1.3, eq. 4.4, Fig. 4.9) and the colour calibration (thesis §5.2.2.1, Fig. 5.9). A colour
// class is an interval [min, max] that may wrap through 0 (min 340, max 20), or equivalently an arc
// [lo, lo + span].
#pragma once

namespace mimic {

// x mod 360, in [0, 360).
double wrap360_deg(double x_deg);
// a - b on the circle, in (-180, 180].
double signed_hue_diff_deg(double a_deg, double b_deg);
// Smallest absolute angle between two hues, in [0, 180].
double hue_distance_deg(double a_deg, double b_deg);

// True when `hue_deg` lies in [min, max], where the interval may wrap through 0 (min > max).
bool hue_in_interval(double hue_deg, double min_deg, double max_deg);
// The hue half-way along the interval [min, max] (wrapping through 0 when min > max).
double hue_interval_centre_deg(double min_deg, double max_deg);

// True when x lies on the arc [lo, lo + span].
bool in_hue_arc(double x_deg, double lo_deg, double span_deg);
// Length of the intersection of arcs [a_lo, a_lo + a_span] and [b_lo, b_lo + b_span].
double hue_arc_overlap_deg(double a_lo_deg, double a_span_deg, double b_lo_deg, double b_span_deg);

}  // namespace mimic
