// `smoother`: position and orientation smoothing of each trajectory piece (issue 5 points 3-4).
// method thesis = §4.4.1.1 B-spline + §4.4.1.2 Squad; method time_spline (default) = smoothing
// spline in time with its weight set from the tracking noise (see smooth.hpp for why).
#include <mimic/plugin.hpp>

#include "smooth.hpp"

namespace {

using mimic::trajectory::OrientationSmoothing;
using mimic::trajectory::SmoothMethod;

class Smoother : public mimic::Stage {
 public:
  static void declare(mimic::StageSpec& s) {
    s.name("smoother")
        .doc(
            "smooths position and orientation: thesis B-spline + Squad (method thesis) or a "
            "time-parameterised smoothing spline set from the tracking noise (time_spline)");
    s.input<mimic::Trajectory>("trajectory");
    s.output<mimic::Trajectory>("trajectory");
    s.choice("method", "time_spline", {"time_spline", "thesis", "none"})
        .doc("thesis: §4.4.1.1 chord-length B-spline; time_spline: samples stay at their time");
    s.choice("orientation", "default", {"default", "squad", "spline", "none"})
        .doc("orientation smoothing; default: squad for thesis, spline for time_spline");
    s.integer("decimate", 3).range(1, 100).doc("thesis: every s-th sample is a control point");
    s.integer("oversample", 4).range(1, 64).doc("output samples per input interval (Table 5.7)");
    s.real("squad_weight", 0.5)
        .range(0, 1)
        .doc("Slerp back toward the measurement (0 = Squad only)");
    s.real("noise_mm", 0).unit("mm").range(0, 100).doc("time_spline: position noise; 0 = estimate");
    s.real("noise_deg", 0)
        .unit("deg")
        .range(0, 45)
        .doc("time_spline: orientation noise; 0 = estimate");
    s.integer("order", 3).range(1, 6).doc("time_spline: order of the penalised time derivative");
  }
  explicit Smoother(const mimic::StageContext& ctx) {
    const auto& m = ctx.params.string("method");
    opt_.method = m == "thesis" ? SmoothMethod::thesis
                  : m == "none" ? SmoothMethod::none
                                : SmoothMethod::time_spline;
    const auto& o = ctx.params.string("orientation");
    opt_.orientation = o == "squad"                          ? OrientationSmoothing::squad
                       : o == "spline"                       ? OrientationSmoothing::spline
                       : o == "none"                         ? OrientationSmoothing::none
                       : opt_.method == SmoothMethod::thesis ? OrientationSmoothing::squad
                                                             : OrientationSmoothing::spline;
    opt_.decimate = int(ctx.params.integer("decimate"));
    opt_.oversample = int(ctx.params.integer("oversample"));
    opt_.squad_weight = ctx.params.real("squad_weight");
    opt_.noise_mm = ctx.params.real("noise_mm");
    opt_.noise_deg = ctx.params.real("noise_deg");
    opt_.order = int(ctx.params.integer("order"));
  }
  void process(const mimic::Input& in, mimic::Emitter& out) override {
    auto tr = mimic::trajectory::smooth_trajectory(in.packet.get<mimic::Trajectory>(), opt_);
    out.emit("trajectory", mimic::Packet::make(std::move(tr), in.packet.frame(), in.packet.t_s()));
  }

 private:
  mimic::trajectory::SmoothOptions opt_;
};

}  // namespace

MIMIC_PLUGIN("smoother", "trajectory smoothing (thesis B-spline/Squad or time spline)") {
  registrar.add_stage<Smoother>();
}
