#include "mimic/gap_filler/gap_fill.hpp"

#include <cmath>
#include <cstdio>

#include "mimic/geometry/quaternion_interp.hpp"

namespace mimic::trajectory {

Trajectory fill_gaps(const Trajectory& in, const GapFillOptions& opt,
                     std::vector<std::string>& warnings) {
  Trajectory out;
  out.io = in.io;
  out.long_gaps = in.long_gaps;
  out.period_s = opt.period_s > 0 ? opt.period_s : in.period_s;
  out.lost_poses = in.lost_poses;
  out.filled_samples = in.filled_samples;
  out.glitch_samples = in.glitch_samples;
  out.notes = in.notes;
  const double period = out.period_s;
  for (const auto& piece : in.pieces) {
    std::vector<TrajectorySample> cur;
    cur.reserve(piece.size());
    for (size_t i = 0; i < piece.size(); ++i) {
      if (i > 0 && period > 0) {
        const auto& a = piece[i - 1];
        const auto& b = piece[i];
        const double gap = b.t_s - a.t_s;
        if (gap > 1.5 * period) {
          if (gap <= opt.max_gap_s + 1e-9) {
            const int steps = std::max(2, int(std::lround(gap / period)));
            for (int k = 1; k < steps; ++k) {
              const double u = double(k) / steps;
              TrajectorySample s;
              s.t_s = a.t_s + u * gap;
              s.position_mm = a.position_mm + u * (b.position_mm - a.position_mm);
              s.orientation = slerp(a.orientation, b.orientation, u);  // the short arc
              s.source = SampleSource::filled;
              s.frame = (b.frame - a.frame == steps) ? a.frame + k : -1;
              cur.push_back(s);
              ++out.filled_samples;
            }
          } else {
            char buf[200];
            std::snprintf(buf, sizeof buf,
                          "gap of %.3f s from t = %.3f s to t = %.3f s is longer than max_gap_s = "
                          "%.3f s: the path is split there",
                          gap, a.t_s, b.t_s, opt.max_gap_s);
            warnings.push_back(buf);
            out.notes.push_back(buf);
            out.long_gaps.push_back({a.t_s, b.t_s});
            out.pieces.push_back(std::move(cur));
            cur = {};
          }
        }
      }
      cur.push_back(piece[i]);
    }
    if (!cur.empty()) out.pieces.push_back(std::move(cur));
  }
  if (out.filled_samples > in.filled_samples)
    out.notes.push_back(std::to_string(out.filled_samples - in.filled_samples) +
                        " samples filled across short gaps");
  return out;
}

}  // namespace mimic::trajectory
