// marker_pose: 3D LED candidates -> six-DoF marker pose (thesis §4.3.1.5-4.3.1.6, + refine).
#include <mimic/marker_model.hpp>
#include <mimic/packets/candidates.hpp>
#include <mimic/packets/pose.hpp>
#include <mimic/plugin.hpp>
#include <mimic/rig_calibration.hpp>

#include "marker_pose_estimation.hpp"

namespace {

class MarkerPoseStage : public mimic::Stage {
 public:
  static void declare(mimic::StageSpec& s) {
    s.name("marker_pose")
        .doc(
            "marker pose: sphere fit with ambiguity search, star identification, Kabsch "
            "(thesis §4.3.1.5-4.3.1.6), then reprojection refinement");
    s.input<mimic::CandidateSet>("candidates");
    s.output<mimic::MarkerPose>("pose");
    s.boolean("refine", true)
        .doc(
            "minimise the reprojection error of every identified LED in every camera (robust "
            "Levenberg-Marquardt); false: the thesis' sphere centre + Kabsch");
    s.boolean("partial_stars", true)
        .doc("also identify from an LED with two neighbours when no complete star is seen");
    s.integer("min_leds", 4).range(4, 1000).doc("fewer identified LEDs: lost");
    s.real("radius_tol_mm", 4.0).range(0.01, 100).unit("mm").doc("fitted radius vs the marker's");
    s.real("shell_tol_mm", 4.0)
        .range(0.01, 100)
        .unit("mm")
        .doc("largest distance of an LED from the fitted shell");
    s.real("spacing_tol_mm", 5.0).range(0.01, 100).unit("mm").doc("neighbour distance tolerance");
    s.real("ident_tol_mm", 6.0)
        .range(0.01, 100)
        .unit("mm")
        .doc("predicted-to-observed LED distance of an identification");
    s.integer("max_candidates", 40)
        .range(4, 63)
        .doc("candidates entering the sphere search (lowest residuals)");
    s.integer("max_fits", 3000)
        .range(1, 10000000)
        .doc("sphere fits per frame before the frame is lost");
    s.real("visibility_margin_deg", 15.0)
        .range(0, 90)
        .unit("deg")
        .doc("slack on the emission cone when rejecting impossible identifications");
    s.real("huber_px", 1.0)
        .range(0.01, 100)
        .unit("px")
        .doc("robust loss threshold of the refinement");
    s.real("outlier_px", 4.0)
        .range(0.1, 1000)
        .unit("px")
        .doc("views off by more after refinement are dropped");
    s.real("max_rms_px", 2.0)
        .range(0.01, 1000)
        .unit("px")
        .doc("refined RMS reprojection residual above this: lost");
    s.resource("rig", "rig_calibration").doc("camera models");
    s.resource("marker", "marker_model").doc("LED positions, colours, neighbours");
  }

  explicit MarkerPoseStage(const mimic::StageContext& ctx) : est_(make(ctx)) {}

  void process(const mimic::Input& in, mimic::Emitter& out) override {
    const auto& c = in.packet.get<mimic::CandidateSet>();
    mimic::MarkerPose p = est_.estimate(c);
    out.emit("pose", mimic::Packet::make(std::move(p), c.frame, c.t_s));
  }

 private:
  static mimic::pose::PoseEstimator make(const mimic::StageContext& ctx) {
    const auto& p = ctx.params;
    mimic::pose::PoseConfig cfg;
    cfg.refine = p.boolean("refine");
    cfg.partial_stars = p.boolean("partial_stars");
    cfg.min_leds = static_cast<int>(p.integer("min_leds"));
    cfg.radius_tol_mm = p.real("radius_tol_mm");
    cfg.shell_tol_mm = p.real("shell_tol_mm");
    cfg.spacing_tol_mm = p.real("spacing_tol_mm");
    cfg.ident_tol_mm = p.real("ident_tol_mm");
    cfg.max_candidates = static_cast<int>(p.integer("max_candidates"));
    cfg.max_fits = static_cast<int>(p.integer("max_fits"));
    cfg.visibility_margin_deg = p.real("visibility_margin_deg");
    cfg.huber_px = p.real("huber_px");
    cfg.outlier_px = p.real("outlier_px");
    cfg.max_rms_px = p.real("max_rms_px");
    return mimic::pose::PoseEstimator(*ctx.resource<mimic::MarkerModel>("marker"),
                                      ctx.resource<mimic::RigCalibration>("rig")->cameras, cfg);
  }
  mimic::pose::PoseEstimator est_;
};

}  // namespace

MIMIC_PLUGIN("marker_pose", "Six-DoF marker pose") { registrar.add_stage<MarkerPoseStage>(); }
