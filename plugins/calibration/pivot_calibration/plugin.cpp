// pivot_calibration: tracked poses of a tool pivoting in a fixed divot -> TOOL.yaml (the tip in
// the marker frame, the divot in the base frame), written only from a fit that succeeded.
#include <cstdio>
#include <mimic/packets/pose.hpp>
#include <mimic/pivot_calibration/pivot_fit.hpp>
#include <mimic/plugin.hpp>
#include <mimic/tool_calibration.hpp>
#include <mimic/trajectory_io.hpp>

namespace {

namespace pc = mimic::pivot_calibration;

// The fit's defaults are PivotSettings' own.
struct PivotOptions {
  std::string path;
  int min_poses = pc::PivotSettings{}.min_poses;
  double min_conditioning = pc::PivotSettings{}.min_conditioning;
  double reject_factor = pc::PivotSettings{}.reject_factor;
};

class PivotCalibration : public mimic::Stage {
 public:
  using Options = PivotOptions;
  static void declare(mimic::StageSpec& s) {
    s.name("pivot_calibration")
        .doc(
            "tool-tip calibration: a least-squares pivot fit of poses turning about a fixed "
            "divot, with outlier rejection; writes TOOL.yaml (tip_mm in the marker frame)");
    s.input<mimic::MarkerPose>("poses", "tracked poses; only status ok is used");
    s.bind_path("path", &Options::path).output().required().doc("TOOL.yaml to write");
    s.bind("min_poses", &Options::min_poses)
        .range(3, 1000000)
        .doc("fewest tracked poses the fit accepts (after rejecting outliers)");
    s.bind("min_conditioning", &Options::min_conditioning)
        .range(0.001, 1)
        .doc(
            "smallest singular value of the stacked pivot system / sqrt(poses) below which the "
            "rotation is too small (degenerate); ±30 deg of tilt gives about 0.15");
    s.bind("reject_factor", &Options::reject_factor)
        .range(1.5, 100)
        .doc("a pose whose residual exceeds this many times the median is rejected, then refit");
  }

  PivotCalibration(const mimic::StageContext&, const Options& o) : o_(o) {}

  void process(const mimic::Input& in, mimic::Emitter&) override {
    const auto& p = in.packet.get<mimic::MarkerPose>();
    ++rows_;
    if (p.status != mimic::PoseStatus::ok) return;
    poses_.push_back({p.frame, p.orientation, p.position_mm});
  }

  void finish(mimic::Emitter& out) override {
    if (poses_.empty())
      throw std::runtime_error(
          "pivot_calibration: no tracked pose (status ok) among " + std::to_string(rows_) +
          " rows; the marker was lost throughout, nothing written to " + o_.path);
    pc::PivotSettings s;
    s.min_poses = o_.min_poses;
    s.min_conditioning = o_.min_conditioning;
    s.reject_factor = o_.reject_factor;
    pc::PivotFit fit;
    try {
      fit = pc::fit_pivot(poses_, s);
    } catch (const pc::PivotError& e) {
      throw std::runtime_error(std::string(e.what()) + " (" + std::to_string(poses_.size()) +
                               " of " + std::to_string(rows_) +
                               " rows tracked); nothing written to " + o_.path);
    }
    mimic::ToolCalibration t;
    t.tip_mm = fit.tip_mm;
    t.pivot_mm = fit.pivot_mm;
    t.rms_mm = fit.rms_mm;
    t.max_mm = fit.max_mm;
    t.poses_used = int(fit.poses_used);
    t.poses_rejected = int(fit.rejected_frames.size());
    mimic::write_text_file(o_.path, mimic::format_tool_yaml(t));
    if (!fit.rejected_frames.empty()) {
      std::string frames;
      for (size_t i = 0; i < fit.rejected_frames.size() && i < 20; ++i)
        frames += (i ? ", " : "") + std::to_string(fit.rejected_frames[i]);
      if (fit.rejected_frames.size() > 20) frames += ", ...";
      out.warn("pivot_calibration: " + std::to_string(fit.rejected_frames.size()) +
               " outlier poses rejected (frames " + frames + ")");
    }
    std::fprintf(stderr,
                 "pivot_calibration: tip (%.3f, %.3f, %.3f) mm in the marker frame, pivot (%.3f, "
                 "%.3f, %.3f) mm, rms %.3f mm, max %.3f mm, %zu of %zu poses (%zu rows), "
                 "conditioning %.3f, rotation spread %.1f deg; written to %s\n",
                 fit.tip_mm.x(), fit.tip_mm.y(), fit.tip_mm.z(), fit.pivot_mm.x(), fit.pivot_mm.y(),
                 fit.pivot_mm.z(), fit.rms_mm, fit.max_mm, fit.poses_used, poses_.size(), rows_,
                 fit.conditioning, fit.rotation_spread_deg, o_.path.c_str());
  }

 private:
  Options o_;
  std::vector<pc::PivotPose> poses_;
  size_t rows_ = 0;
};

}  // namespace

MIMIC_PLUGIN("pivot_calibration", "tool-tip (pivot) calibration") {
  registrar.add_stage<PivotCalibration>();
}
