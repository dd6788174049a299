// epipolar_matcher: blobs of N cameras -> 3D LED candidates (thesis §4.3.1.4).
#include <mimic/marker_model.hpp>
#include <mimic/packets/blobs.hpp>
#include <mimic/packets/candidates.hpp>
#include <mimic/plugin.hpp>
#include <mimic/rig_calibration.hpp>
#include <stdexcept>

#include "epipolar_matching.hpp"

namespace {

class EpipolarMatcherStage : public mimic::Stage {
 public:
  static void declare(mimic::StageSpec& s) {
    s.name("epipolar_matcher")
        .doc(
            "3D LED candidates from blobs of every camera pair under the epipolar constraint, "
            "ambiguities kept (thesis §4.3.1.4, Fig. 4.12)");
    s.input<mimic::BlobSet>("blobs");
    s.output<mimic::CandidateSet>("candidates");
    s.real("threshold_px", 2.0)
        .range(0.05, 100)
        .unit("px")
        .doc("largest symmetric epipolar distance and triangulation residual of a match");
    s.strings("confusable", {"yellow:red"})
        .doc(
            "colour pairs TRUE:READ_AS that may match each other (yellow read as red, thesis "
            "Table 5.3); empty list: colours must agree");
    s.integer("max_blobs_per_camera", 200)
        .range(1, 100000)
        .doc("a camera with more blobs is ignored for that frame (noise storm)");
    s.integer("max_candidates", 400).range(1, 100000).doc("keep at most this many candidates");
    s.resource("rig", "rig_calibration").doc("camera models");
    s.resource("marker", "marker_model").doc("colour names for `confusable`");
  }

  explicit EpipolarMatcherStage(const mimic::StageContext& ctx) : matcher_(make(ctx)) {}

  void process(const mimic::Input& in, mimic::Emitter& out) override {
    const auto& blobs = in.packet.get<mimic::BlobSet>();
    mimic::CandidateSet c = matcher_.match(blobs);
    out.emit("candidates", mimic::Packet::make(std::move(c), blobs.frame, blobs.t_s));
  }

 private:
  static mimic::epipolar::Matcher make(const mimic::StageContext& ctx) {
    const auto rig = ctx.resource<mimic::RigCalibration>("rig");
    const auto marker = ctx.resource<mimic::MarkerModel>("marker");
    mimic::epipolar::MatcherConfig cfg;
    cfg.threshold_px = ctx.params.real("threshold_px");
    cfg.max_blobs_per_camera = static_cast<int>(ctx.params.integer("max_blobs_per_camera"));
    cfg.max_candidates = static_cast<int>(ctx.params.integer("max_candidates"));
    for (const std::string& pair : ctx.params.strings("confusable")) {
      const auto colon = pair.find(':');
      if (colon == std::string::npos) {
        throw std::runtime_error("epipolar_matcher: confusable entry '" + pair +
                                 "' is not TRUE:READ_AS (e.g. yellow:red)");
      }
      const int truth = marker->colour_index(pair.substr(0, colon));
      const int read_as = marker->colour_index(pair.substr(colon + 1));
      if (truth < 0 || read_as < 0) {
        throw std::runtime_error("epipolar_matcher: confusable entry '" + pair +
                                 "' names a colour the marker '" + marker->name +
                                 "' does not have");
      }
      cfg.confusable.emplace_back(truth, read_as);
    }
    return mimic::epipolar::Matcher(rig->cameras, cfg);
  }
  mimic::epipolar::Matcher matcher_;
};

}  // namespace

MIMIC_PLUGIN("epipolar_matcher", "Epipolar N-view LED matching") {
  registrar.add_stage<EpipolarMatcherStage>();
}
