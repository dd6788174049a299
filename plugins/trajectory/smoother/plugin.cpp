// `smoother`: position and orientation smoothing of each trajectory piece. method thesis =
// §4.4.1.1 B-spline + §4.4.1.2 Squad; method time_spline (default) = smoothing spline in time with
// its weight set from the tracking noise (see smooth.hpp for why).
#include <mimic/plugin.hpp>
#include <mimic/smoother/smooth.hpp>

namespace {

using mimic::trajectory::OrientationSmoothing;
using mimic::trajectory::SmoothMethod;

class Smoother : public mimic::Stage {
 public:
  using Options = mimic::trajectory::SmoothOptions;
  static void declare(mimic::StageSpec& s) {
    s.name("smoother")
        .doc(
            "smooths position and orientation: thesis B-spline + Squad (method thesis) or a "
            "time-parameterised smoothing spline set from the tracking noise (time_spline)");
    s.input<mimic::Trajectory>("trajectory");
    s.output<mimic::Trajectory>("trajectory");
    s.bind_choice("method", &Options::method,
                  {{"time_spline", SmoothMethod::time_spline},
                   {"thesis", SmoothMethod::thesis},
                   {"none", SmoothMethod::none}})
        .doc("thesis: §4.4.1.1 chord-length B-spline; time_spline: samples stay at their time");
    s.bind_choice("orientation", &Options::orientation,
                  {{"default", OrientationSmoothing::by_method},
                   {"squad", OrientationSmoothing::squad},
                   {"spline", OrientationSmoothing::spline},
                   {"none", OrientationSmoothing::none}})
        .doc("orientation smoothing; default: squad for thesis, spline for time_spline");
    s.bind("decimate", &Options::decimate)
        .range(1, 100)
        .doc("thesis: every s-th sample is a control point");
    s.bind("oversample", &Options::oversample)
        .range(1, 64)
        .doc("output samples per input interval (Table 5.7)");
    s.bind("squad_weight", &Options::squad_weight)
        .range(0, 1)
        .doc("Slerp back toward the measurement (0 = Squad only)");
    s.bind("noise_mm", &Options::noise_mm)
        .unit("mm")
        .range(0, 100)
        .doc("time_spline: position noise; 0 = estimate");
    s.bind("noise_deg", &Options::noise_deg)
        .unit("deg")
        .range(0, 45)
        .doc("time_spline: orientation noise; 0 = estimate");
    s.bind("order", &Options::order)
        .range(1, 6)
        .doc("time_spline: order of the penalised time derivative");
  }
  Smoother(const mimic::StageContext&, const Options& o) : opt_(o) {}
  void process(const mimic::Input& in, mimic::Emitter& out) override {
    auto tr = mimic::trajectory::smooth_trajectory(in.packet.get<mimic::Trajectory>(), opt_);
    out.emit("trajectory", mimic::Packet::make(std::move(tr), in.packet.frame(), in.packet.t_s()));
  }

 private:
  Options opt_;
};

}  // namespace

MIMIC_PLUGIN("smoother", "trajectory smoothing (thesis B-spline/Squad or time spline)") {
  registrar.add_stage<Smoother>();
}
