#include "mimic/gap_filler/glitches.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <stdexcept>

#include "mimic/text_format.hpp"

namespace mimic::trajectory {

namespace {

constexpr double kNoiseSigmas = 5.0;  // the noise allowance, in standard deviations

// d! f[t_0..t_d] of the positions (the d-th derivative estimate) and the RMS of the same
// combination of white noise of sigma 1 per axis over the three axes.
struct Difference {
  double norm = 0, noise_rms = 0;
};
Difference divided_difference(std::span<const TrajectorySample* const> s) {
  const size_t d = s.size() - 1;
  double factorial = 1;
  for (size_t k = 2; k <= d; ++k) factorial *= double(k);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double c2 = 0;
  for (size_t j = 0; j <= d; ++j) {
    double prod = 1;
    for (size_t m = 0; m <= d; ++m)
      if (m != j) prod *= s[j]->t_s - s[m]->t_s;
    const double c = factorial / prod;
    sum += c * s[j]->position_mm;
    c2 += c * c;
  }
  return {sum.norm(), std::sqrt(3 * c2)};
}

double offset_from_bridge(const TrajectorySample& a, const TrajectorySample& b,
                          const TrajectorySample& x) {
  const double u = (x.t_s - a.t_s) / std::max(1e-12, b.t_s - a.t_s);
  return (x.position_mm - (a.position_mm + u * (b.position_mm - a.position_mm))).norm();
}

// Distance of x from the constant-velocity prediction of the accepted samples (the last two).
double off_prediction(const std::vector<const TrajectorySample*>& tail, const TrajectorySample& x) {
  const TrajectorySample& b = *tail.back();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  if (tail.size() >= 2) {
    const TrajectorySample& a = *tail[tail.size() - 2];
    v = (b.position_mm - a.position_mm) / std::max(1e-12, b.t_s - a.t_s);
  }
  return (x.position_mm - (b.position_mm + v * (x.t_s - b.t_s))).norm();
}

// Single samples off against both neighbours: the centred second divided difference (the
// acceleration) is over the limit plus the noise allowance, and the sample is more than 1.5 times
// as far from the line between its neighbours as each neighbour is from the line between its own
// (a spike of e is e off, its neighbours e/2; the edge of a longer run is no farther off than the
// run's first sample).
std::vector<char> single_sample_spikes(const std::vector<TrajectorySample>& in,
                                       const GlitchOptions& opt, std::vector<Verdict>& why) {
  const size_t n = in.size();
  std::vector<double> off(n, 0.0);
  for (size_t i = 1; i + 1 < n; ++i) off[i] = offset_from_bridge(in[i - 1], in[i + 1], in[i]);
  std::vector<char> spike(n, 0);
  why.assign(n, Verdict{});
  for (size_t i = 1; i + 1 < n; ++i) {
    if (!(off[i] > 1.5 * std::max(off[i - 1], off[i + 1]))) continue;
    const TrajectorySample* const three[3] = {&in[i - 1], &in[i], &in[i + 1]};
    const Difference d = divided_difference(three);
    if (d.norm > opt.max_acceleration_mm_s2 + kNoiseSigmas * opt.noise_mm * d.noise_rms) {
      spike[i] = 1;
      why[i] = {"acceleration", d.norm};
    }
  }
  return spike;
}

// One piece: accepted samples (pieces split at jumps) and the report.
std::vector<std::vector<TrajectorySample>> clean_piece(const std::vector<TrajectorySample>& in,
                                                       const GlitchOptions& opt, GlitchReport& rep,
                                                       std::vector<double>& implausible_t) {
  std::vector<std::vector<TrajectorySample>> out(1);
  out[0].reserve(in.size());
  std::vector<const TrajectorySample*> tail;  // the last accepted samples, oldest first
  auto accept = [&](const TrajectorySample& s) {
    out.back().push_back(s);
    tail.push_back(&s);
    if (tail.size() > 3) tail.erase(tail.begin());
  };
  std::vector<Verdict> why;
  const std::vector<char> spike = single_sample_spikes(in, opt, why);
  for (size_t i = 0; i < in.size();) {
    if (spike[i]) {
      rep.glitches.push_back({in[i].t_s, in[i].t_s, 1,
                              offset_from_bridge(in[i - 1], in[i + 1], in[i]), why[i].limit,
                              why[i].value});
      ++rep.removed_samples;
      implausible_t.push_back(in[i++].t_s);
      continue;
    }
    const Verdict v = tail.empty() ? Verdict{} : check_sample(tail, in[i], opt);
    if (v.plausible()) {
      accept(in[i++]);
      continue;
    }
    // The run i..j is a glitch when sample j + 1 is plausible again from before the run (or the
    // piece ends).
    // The path is back at j + 1 when that sample is plausible from before the run and at most
    // half as far from the prediction of the accepted samples as the farthest sample of the run
    // (the run's own samples, all off by the same amount, can look plausible from afar).
    size_t j = i;
    bool glitch = false;
    double run_off = 0;
    for (; j < in.size() && in[j].t_s - in[i].t_s <= opt.max_glitch_s + 1e-9; ++j) {
      run_off = std::max(run_off, off_prediction(tail, in[j]));
      if (j + 1 == in.size() || (check_sample(tail, in[j + 1], opt).plausible() &&
                                 off_prediction(tail, in[j + 1]) <= 0.5 * run_off)) {
        glitch = true;
        break;
      }
    }
    if (glitch) {
      Glitch g{in[i].t_s, in[j].t_s, j - i + 1, 0, v.limit, v.value};
      for (size_t k = i; k <= j; ++k) {
        g.offset_mm = std::max(
            g.offset_mm, j + 1 < in.size() ? offset_from_bridge(*tail.back(), in[j + 1], in[k])
                                           : (in[k].position_mm - tail.back()->position_mm).norm());
        implausible_t.push_back(in[k].t_s);
      }
      rep.removed_samples += g.samples;
      rep.glitches.push_back(g);
      i = j + 1;
    } else {  // a jump: the path goes on from the new place
      rep.jumps.push_back({tail.back()->t_s, in[i].t_s});
      implausible_t.push_back(in[i].t_s);
      out.emplace_back();
      tail.clear();
      accept(in[i++]);
    }
  }
  return out;
}

// The spans where more than max_glitch_share of the samples of a window are implausible.
void refuse_dense_spans(const std::vector<TrajectorySample>& piece,
                        const std::vector<double>& implausible_t, const GlitchOptions& opt) {
  if (implausible_t.size() < 3) return;
  double begin = 0, end = -1, worst_share = 0;
  size_t worst_bad = 0, worst_all = 0;
  size_t lo = 0, hi = 0, bad_lo = 0, bad_hi = 0;
  // Whole windows only (the last one ends at the piece's end), or the piece when it is shorter.
  const double last_start = std::max(piece.front().t_s, piece.back().t_s - opt.glitch_window_s);
  for (lo = 0; lo < piece.size() && piece[lo].t_s <= last_start + 1e-9; ++lo) {
    const double t0 = piece[lo].t_s, t1 = t0 + opt.glitch_window_s - 1e-9;  // [t0, t0 + W)
    while (hi < piece.size() && piece[hi].t_s < t1) ++hi;
    while (bad_lo < implausible_t.size() && implausible_t[bad_lo] < t0) ++bad_lo;
    while (bad_hi < implausible_t.size() && implausible_t[bad_hi] < t1) ++bad_hi;
    const size_t bad = bad_hi - bad_lo, all = hi - lo;
    const double share = double(bad) / double(std::max<size_t>(all, 1));
    if (bad >= 3 && share > opt.max_glitch_share) {
      if (end < begin) begin = implausible_t[bad_lo];
      // the span reaches to the window's closing instant (the piece's end for the last one)
      size_t last = bad_hi;
      while (last < implausible_t.size() && implausible_t[last] <= t1 + 2e-9) ++last;
      end = std::max(end, implausible_t[last - 1]);
      if (share > worst_share) worst_share = share, worst_bad = bad, worst_all = all;
    }
  }
  if (end >= begin)
    throw std::runtime_error(strformat(
        "the demonstration from t = %.3f s to t = %.3f s is not a hand's motion: up to %zu of "
        "%zu samples in %.1f s (%.0f %%) break the human limits (max_speed_mm_s = %g, "
        "max_acceleration_mm_s2 = %g, max_jerk_mm_s3 = %g); check the tracking of that span "
        "(reflections, a swapped LED, a second marker), or raise max_glitch_share = %g",
        begin, end, worst_bad, worst_all, opt.glitch_window_s, 100 * worst_share,
        opt.max_speed_mm_s, opt.max_acceleration_mm_s2, opt.max_jerk_mm_s3, opt.max_glitch_share));
}

}  // namespace

Verdict check_sample(const std::vector<const TrajectorySample*>& tail, const TrajectorySample& next,
                     const GlitchOptions& opt) {
  const double limits[3] = {opt.max_speed_mm_s, opt.max_acceleration_mm_s2, opt.max_jerk_mm_s3};
  static const char* const names[3] = {"speed", "acceleration", "jerk"};
  const TrajectorySample* s[4];  // the last `order` accepted samples and the next one
  for (size_t order = 1; order <= std::min<size_t>(3, tail.size()); ++order) {
    std::copy(tail.end() - long(order), tail.end(), s);
    s[order] = &next;
    const Difference d = divided_difference({s, order + 1});
    if (d.norm > limits[order - 1] + kNoiseSigmas * opt.noise_mm * d.noise_rms)
      return {names[order - 1], d.norm};
  }
  return {};
}

Trajectory reject_glitches(const Trajectory& in, const GlitchOptions& opt, GlitchReport& rep) {
  if (!opt.enabled) return in;
  Trajectory out = in;
  out.pieces.clear();
  for (const auto& piece : in.pieces) {
    std::vector<double> implausible_t;
    auto cleaned = clean_piece(piece, opt, rep, implausible_t);
    std::sort(implausible_t.begin(), implausible_t.end());
    refuse_dense_spans(piece, implausible_t, opt);
    for (auto& c : cleaned)
      if (!c.empty()) out.pieces.push_back(std::move(c));
  }
  for (const auto& j : rep.jumps) out.long_gaps.push_back(j);
  std::sort(out.long_gaps.begin(), out.long_gaps.end(),
            [](const TimeSpan& a, const TimeSpan& b) { return a.begin_s < b.begin_s; });
  out.glitch_samples += rep.removed_samples;
  for (const auto& m : rep.messages()) out.notes.push_back(m);
  return out;
}

std::vector<std::string> GlitchReport::messages() const {
  std::vector<std::string> m;
  if (!glitches.empty()) {
    std::string times;
    for (size_t k = 0; k < glitches.size() && k < 8; ++k)
      times += (k ? ", " : "") + strformat("%.3f", glitches[k].begin_s);
    if (glitches.size() > 8) times += ", ...";
    const Glitch& w = *std::max_element(
        glitches.begin(), glitches.end(),
        [](const Glitch& a, const Glitch& b) { return a.offset_mm < b.offset_mm; });
    const char* unit = w.limit == "speed"          ? "mm/s"
                       : w.limit == "acceleration" ? "mm/s^2"
                                                   : "mm/s^3";
    m.push_back(strformat(
        "%zu %s removed (%zu %s no hand can produce, left as gaps) at t = %s s; worst at t = "
        "%.3f s: %.1f mm off the path, %s %.4g %s",
        glitches.size(), glitches.size() == 1 ? "glitch" : "glitches", removed_samples,
        removed_samples == 1 ? "sample" : "samples", times.c_str(), w.begin_s, w.offset_mm,
        w.limit.c_str(), w.value, unit));
  }
  for (const auto& j : jumps)
    m.push_back(strformat(
        "the path jumps between t = %.3f s and t = %.3f s faster than a hand can move and stays "
        "there: it is split at the jump",
        j.begin_s, j.end_s));
  return m;
}

}  // namespace mimic::trajectory
