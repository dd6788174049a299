// epipolar_matcher: blobs of N cameras -> 3D LED candidates (thesis §4.3.1.4).
#include <algorithm>
#include <cstdint>
#include <mimic/epipolar_matcher/epipolar_matching.hpp>
#include <mimic/marker_model.hpp>
#include <mimic/packets/blobs.hpp>
#include <mimic/packets/candidates.hpp>
#include <mimic/plugin.hpp>
#include <mimic/rig_calibration.hpp>

namespace {

namespace epipolar = mimic::epipolar;

struct EpipolarMatcherOptions {
  double threshold_px = epipolar::MatcherConfig{}.threshold_px;
  std::vector<std::string> confusable{"yellow:red"};
  int max_blobs_per_camera = epipolar::MatcherConfig{}.max_blobs_per_camera;
  int max_candidates = epipolar::MatcherConfig{}.max_candidates;
};

class EpipolarMatcherStage : public mimic::Stage {
 public:
  using Options = EpipolarMatcherOptions;
  static void declare(mimic::StageSpec& s) {
    s.name("epipolar_matcher")
        .doc(
            "3D LED candidates from blobs of every camera pair under the epipolar constraint, "
            "ambiguities kept (thesis §4.3.1.4, Fig. 4.12)");
    s.input<mimic::BlobSet>("blobs");
    s.output<mimic::CandidateSet>("candidates");
    s.bind("threshold_px", &Options::threshold_px)
        .range(0.05, 100)
        .unit("px")
        .doc("largest symmetric epipolar distance and triangulation residual of a match");
    s.bind("confusable", &Options::confusable)
        .doc(
            "colour pairs TRUE:READ_AS that may match each other (yellow read as red, thesis "
            "Table 5.3); empty list: colours must agree");
    s.bind("max_blobs_per_camera", &Options::max_blobs_per_camera)
        .range(1, 100000)
        .doc("a camera with more blobs is ignored for that frame (noise storm)");
    s.bind("max_candidates", &Options::max_candidates)
        .range(1, 100000)
        .doc("keep at most this many candidates");
    s.resource<mimic::RigCalibration>("rig").doc("camera models");
    s.resource<mimic::MarkerModel>("marker").doc("colour names for `confusable`");
  }

  EpipolarMatcherStage(const mimic::StageContext& ctx, const Options& options)
      : matcher_(ctx.resource<mimic::RigCalibration>("rig")->cameras,
                 config(options, *ctx.resource<mimic::MarkerModel>("marker"))) {}

  void process(const mimic::Input& in, mimic::Emitter& out) override {
    const auto& blobs = in.packet.get<mimic::BlobSet>();
    mimic::CandidateSet c = matcher_.match(blobs);
    check_cameras_match(blobs, c, out);
    out.emit("candidates", mimic::Packet::make(std::move(c), blobs.frame, blobs.t_s));
  }

 private:
  // Swapped cameras (or another rig's calibration) look like this from the first frames on: every
  // camera sees LEDs, but almost no blob lies on the epipolar line of a blob of another camera.
  // Judged once, on the first kLeadingSets frame sets in which every camera sees at least 3 blobs:
  // fewer candidates than a quarter of the blobs of the camera seeing fewest is a warning, and
  // each such set says why in its status (the pose stage's lost reason).
  static constexpr int kLeadingSets = 25;
  void check_cameras_match(const mimic::BlobSet& blobs, mimic::CandidateSet& c,
                           mimic::Emitter& out) {
    if (judged_ || blobs.cameras.size() < 2) return;
    size_t fewest = SIZE_MAX;
    for (const auto& cam : blobs.cameras) fewest = std::min(fewest, cam.ok ? cam.blobs.size() : 0);
    if (fewest < 3) return;
    const std::string why =
        "almost no epipolar match although every camera sees LEDs: are the "
        "cameras in another order than in the rig calibration (swapped), or "
        "is it another rig's calibration?";
    if (c.candidates.size() * 4 < fewest && c.status.empty()) c.status = why;
    leading_candidates_ += c.candidates.size();
    leading_blobs_ += fewest;
    if (++leading_sets_ < kLeadingSets) return;
    judged_ = true;
    if (leading_candidates_ * 4 < leading_blobs_)
      out.warn("the first " + std::to_string(kLeadingSets) + " frame sets with LEDs in every " +
               "camera gave " + std::to_string(leading_candidates_) + " candidates for " +
               std::to_string(leading_blobs_) + " blobs (of the camera seeing fewest): " + why);
  }
  size_t leading_candidates_ = 0, leading_blobs_ = 0;
  int leading_sets_ = 0;
  bool judged_ = false;

  static epipolar::MatcherConfig config(const Options& o, const mimic::MarkerModel& marker) {
    epipolar::MatcherConfig c;
    c.threshold_px = o.threshold_px;
    c.max_blobs_per_camera = o.max_blobs_per_camera;
    c.max_candidates = o.max_candidates;
    c.confusable = mimic::confusable_colour_pairs(marker, o.confusable, "epipolar_matcher");
    return c;
  }
  epipolar::Matcher matcher_;
};

}  // namespace

MIMIC_PLUGIN("epipolar_matcher", "Epipolar N-view LED matching") {
  registrar.add_stage<EpipolarMatcherStage>();
}
