// Trajectory smoothing (thesis §4.4.1).
//
// method thesis (§4.4.1.1-4.4.1.2): a clamped cubic B-spline whose control points are every
// `decimate`-th sample, knots from averaged chord-length parameters (eq. 4.15-4.17), evaluated at
// the chord-length parameters of the original samples (and k-fold in between for `oversample`);
// times are the original timestamps (linearly interpolated when oversampled) and speeds the
// original ones, |P_{i+1} - P_i| / (t_{i+1} - t_i) (eq. 4.24), linearly interpolated. The
// orientation is the Squad filter (eq. 4.20-4.22) with the weighted Slerp back toward the
// measurement.
//
// method time_spline (the default: on the synthetic spray demonstration it keeps the operator's
// timing, which the chord-length parameters of the thesis method do not): a smoothing
// spline in TIME — the Whittaker-Henderson penalised least squares with a penalty on the
// `order`-th divided differences in time (a discrete smoothing spline), so every filtered sample
// stays at its own timestamp and speeds are those of the operator. The smoothing weight is set
// from the tracking noise: sigma is estimated per axis from the noise floor of the spectrum
// (estimate_noise_sigma, unless given), and lambda minimises Stein's unbiased risk estimate
// RSS/sigma^2 + 2 tr(H) (tr(H) from the filter's frequency response). Oversampled samples lie on
// the cubic Hermite curve through the smoothed samples.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "mimic/packets/trajectory.hpp"

namespace mimic::trajectory {

enum class SmoothMethod { thesis, time_spline, none };
// by_method: squad for the thesis method, spline for time_spline.
enum class OrientationSmoothing { by_method, squad, spline, none };

struct SmoothOptions {
  SmoothMethod method = SmoothMethod::time_spline;
  OrientationSmoothing orientation = OrientationSmoothing::by_method;
  int decimate = 3;           // thesis: every s-th point is a control point
  int oversample = 4;         // output samples per input interval
  double squad_weight = 0.5;  // Slerp(q^s, q, w): 0 = Squad value, 1 = measurement
  double noise_mm = 0;        // time_spline: position noise; 0 = estimate from the data
  double noise_deg = 0;       // time_spline: orientation noise; 0 = estimate
  int order = 3;              // time_spline: order of the penalised differences
};

// One continuous piece. Fewer than 2 samples pass through unchanged.
std::vector<TrajectorySample> smooth_piece(std::span<const TrajectorySample> in,
                                           const SmoothOptions& opt);
Trajectory smooth_trajectory(const Trajectory& in, const SmoothOptions& opt);

// --- building blocks, exposed for tests ---
// Noise standard deviation of a uniformly sampled signal: the white-noise floor of its spectrum
// above half the Nyquist frequency (Welch's periodogram, Hann windows of 128 samples with half
// overlap, of the first differences with their gain 4 sin^2(w/2) divided out), taken as the
// lower quartile of the periodogram values: the motion's harmonics and hand tremor are lines
// that fill a minority of the bins, and differences of any order would keep them (a tremor near
// the Nyquist frequency passes a difference filter almost whole). Fewer than 129 samples:
// estimate_noise_sigma_mad.
double estimate_noise_sigma(std::span<const double> y);
// 1.4826 MAD(4th differences) / sqrt(70): exact for white noise on a slow motion.
double estimate_noise_sigma_mad(std::span<const double> y);
// Caps every sigma at their median (the lower one of the middle two for an even count).
void cap_noise_sigmas(std::span<double> sigma);
// Whittaker-Henderson: argmin sum w_i (y_i - z_i)^2 + lambda sum (D^d z)_i^2 with D^d the d-th
// divided differences in t, scaled by d! h^d (h = median step) so that lambda is in sample units.
// `y` is n x dims (row-major: y[i*dims + k]). Returns z, same layout.
std::vector<double> whittaker_smooth(std::span<const double> t, std::span<const double> y, int dims,
                                     std::span<const double> w, double lambda, int order);
// Approximate trace of the hat matrix for n uniformly spaced samples.
double whittaker_trace(size_t n, double lambda, int order);
// The lambda minimising SURE (sigma per dimension), and the smoothed values.
double choose_lambda_sure(std::span<const double> t, std::span<const double> y, int dims,
                          std::span<const double> w, std::span<const double> sigma, int order,
                          std::vector<double>* z_out = nullptr);

}  // namespace mimic::trajectory
