// led_blobs stage: a thin adapter from ports and parameters onto led_blobs::detect (led_blobs.hpp).
#include <map>
#include <mimic/marker_model.hpp>
#include <mimic/packets/blobs.hpp>
#include <mimic/packets/frames.hpp>
#include <mimic/plugin.hpp>
#include <mimic/rig_calibration.hpp>

#include "led_blobs.hpp"

namespace {

using namespace mimic;

class LedBlobs : public Stage {
 public:
  static void declare(StageSpec& s) {
    s.name("led_blobs")
        .doc(
            "LED clusters per camera with sub-pixel centroid, mean hue (eq. 4.4) and colour class "
            "(thesis §4.3.1.3); works on the Bayer RGGB mosaic without debayering, and on RGB");
    s.input<FrameSet>("frames", "synchronised frames (rgb8, bgr8, bayer_rggb8 or mono8)");
    s.output<BlobSet>("blobs", "per camera: blobs, or ok = false with a status");
    s.integer("threshold_r", 12).range(1, 255).unit("DN").doc("red channel threshold");
    s.integer("threshold_g", 12).range(1, 255).unit("DN").doc("green channel threshold");
    s.integer("threshold_b", 12).range(1, 255).unit("DN").doc("blue channel threshold");
    s.integer("min_area_px", 4)
        .range(1, 1000000)
        .unit("px")
        .doc("smaller cluster footprints are dropped (a Bayer 2x2 cell counts 4 px)");
    s.real("hot_pixel_ratio", 0.08)
        .range(0, 1)
        .doc(
            "a cluster of one lit pixel is a hot pixel unless its same-channel neighbours hold "
            "this "
            "share of its value on average (a small real spot spreads light onto them)");
    s.integer("max_area_px", 2500)
        .range(1, 100000000)
        .unit("px")
        .doc("larger clusters are not LED spots (lamps, reflections)");
    s.real("max_elongation", 3.0)
        .range(0, 1000)
        .doc(
            "bounding-box length over width (+1 each) above which a cluster is not an LED spot; 0 "
            "= off");
    s.real("min_fill", 0.4)
        .range(0, 1)
        .doc(
            "clusters filling less of their bounding box are not spots (diagonal lamp streaks); 0 "
            "= off");
    s.real("window_sigma_px", 2.0)
        .range(0, 10)
        .unit("px")
        .doc(
            "Gaussian window of the sub-pixel refinement (iterated windowed centroid); 0 = the "
            "thresholded centroid only");
    s.integer("max_clusters", 4096)
        .range(1, 10000000)
        .doc(
            "cap on clusters per image: when more start, the image is abandoned with ok = false "
            "and a "
            "status (bounds time and memory on speckle frames)");
    s.real("max_bright_fraction", 0.05)
        .range(0, 1)
        .doc(
            "share of pixels above threshold beyond which the frame is reported saturated/flooded");
    s.real("min_saturation", 0.15)
        .range(0, 1)
        .doc("clusters less saturated than this are white light: colour unknown");
    s.resource("rig", "rig_calibration").doc("per-camera hue classes (hue_classes), if calibrated");
    s.resource("marker", "marker_model").doc("colour set and default hue classes");
  }

  explicit LedBlobs(const StageContext& ctx)
      : rig_(ctx.resource<RigCalibration>("rig")), marker_(ctx.resource<MarkerModel>("marker")) {
    p_.threshold_r = static_cast<int>(ctx.params.integer("threshold_r"));
    p_.threshold_g = static_cast<int>(ctx.params.integer("threshold_g"));
    p_.threshold_b = static_cast<int>(ctx.params.integer("threshold_b"));
    p_.min_area_px = static_cast<int>(ctx.params.integer("min_area_px"));
    p_.max_area_px = static_cast<int>(ctx.params.integer("max_area_px"));
    p_.hot_pixel_ratio = ctx.params.real("hot_pixel_ratio");
    p_.max_elongation = ctx.params.real("max_elongation");
    p_.max_clusters = static_cast<int>(ctx.params.integer("max_clusters"));
    p_.min_fill = ctx.params.real("min_fill");
    p_.window_sigma_px = ctx.params.real("window_sigma_px");
    p_.max_bright_fraction = ctx.params.real("max_bright_fraction");
    p_.min_saturation = ctx.params.real("min_saturation");
    if (p_.min_area_px > p_.max_area_px)
      throw std::runtime_error("led_blobs: min_area_px (" + std::to_string(p_.min_area_px) +
                               ") is larger than max_area_px (" + std::to_string(p_.max_area_px) +
                               ")");
    // Fail at start-up, not on the first frame, if the calibration names an unknown colour.
    for (size_t i = 0; i < rig_->cameras.size(); ++i)
      classes_.push_back(led_blobs::classes_for_camera(*marker_, rig_.get(), static_cast<int>(i)));
  }

  void process(const Input& in, Emitter& out) override {
    const auto& frames = in.packet.get<FrameSet>();
    BlobSet set;
    set.frame = frames.frame;
    set.t_s = frames.t_s;
    set.cameras.resize(frames.cameras.size());
    while (classes_.size() < frames.cameras.size())
      classes_.push_back(
          led_blobs::classes_for_camera(*marker_, rig_.get(), static_cast<int>(classes_.size())));
    if (frames.cameras.size() != rig_->cameras.size() && !warned_count_) {
      warned_count_ = true;
      out.warn("frame " + std::to_string(frames.frame) + ": " +
               std::to_string(frames.cameras.size()) + " cameras, but the rig calibration has " +
               std::to_string(rig_->cameras.size()) +
               "; cameras beyond it use the marker's default hue classes");
    }
    for (size_t i = 0; i < frames.cameras.size(); ++i) {
      const auto& cam = frames.cameras[i];
      auto& cb = set.cameras[i];
      if (!cam.ok) {
        cb.ok = false;
        cb.status =
            "frame lost: " + (cam.status.empty() ? std::string("no reason given") : cam.status);
      } else {
        cb = led_blobs::detect(cam.image, p_, classes_[i], ws_);
      }
      if (!cb.ok) note(out, frames.frame, static_cast<int>(i), cb.status);
    }
    out.emit("blobs", Packet::make(std::move(set), frames.frame, frames.t_s));
  }

  void finish(Emitter& out) override {
    for (const auto& [cam, n] : bad_)
      if (n > kWarnEach)
        out.warn("camera " + std::to_string(cam) + ": " + std::to_string(n) +
                 " frames without blobs in total (only the first " + std::to_string(kWarnEach) +
                 " were reported one by one)");
  }

 private:
  static constexpr int kWarnEach = 5;
  void note(Emitter& out, int64_t frame, int cam, const std::string& status) {
    if (++bad_[cam] <= kWarnEach)
      out.warn("camera " + std::to_string(cam) + ", frame " + std::to_string(frame) + ": " +
               status);
  }

  std::shared_ptr<const RigCalibration> rig_;
  std::shared_ptr<const MarkerModel> marker_;
  led_blobs::DetectorParams p_;
  std::vector<std::vector<led_blobs::HueInterval>> classes_;
  led_blobs::Workspace ws_;
  std::map<int, int> bad_;
  bool warned_count_ = false;
};

}  // namespace

MIMIC_PLUGIN("led_blobs", "LED blob detector (thesis §4.3.1.3)") {
  registrar.add_stage<LedBlobs>();
}
