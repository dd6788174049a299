// synthetic_rig: the virtual demonstrator (issue 3 point 3). A thin adapter from parameters and
// resources onto scenario.hpp (the scripted demonstration) and render.hpp (image formation).
#include <mimic/marker_model.hpp>
#include <mimic/packets/frames.hpp>
#include <mimic/packets/io_event.hpp>
#include <mimic/packets/led_truth.hpp>
#include <mimic/packets/pose.hpp>
#include <mimic/plugin.hpp>
#include <mimic/rig_calibration.hpp>

#include "render.hpp"
#include "scenario.hpp"

namespace {

class SyntheticRig : public mimic::Source {
 public:
  static void declare(mimic::StageSpec& s) {
    s.name("synthetic_rig")
        .doc(
            "virtual sincrovision rig: renders the marker along a scripted demonstration, with "
            "ground truth (issue 3; thesis §3.3.4, §5.1, §5.2)");
    s.output<mimic::FrameSet>("frames", "rendered synchronised frames");
    s.output<mimic::MarkerPose>("truth", "the true marker pose at mid-exposure (status ok)");
    s.output<mimic::LedTruth>("led_truth", "true pixel and visibility of every LED per camera");
    s.output<mimic::IoEvent>("io", "spray trigger, turntable, lit colour");
    s.resource("rig", "rig_calibration").doc("the true rig geometry (any number of cameras)");
    s.resource("marker", "marker_model").doc("the marker to render");
    s.choice("scenario", "spray", {"spray", "grid", "orientations", "colour_calibration", "csv"})
        .doc(
            "the demonstration: thesis §5.2.4 spray pass, §5.2.3 grid and orientation sweeps, "
            "§5.2.2.1 colour calibration, or poses from a CSV");
    s.optional("poses", mimic::ParamType::path)
        .doc("scenario csv: file with header frame,t,x,y,z,qw,qx,qy,qz (s, mm)");
    s.integer("frame_count", 0)
        .at_least(0)
        .doc("stop after this many frames (0: the whole scenario)");
    s.real("fps", 25.0).range(0.1, 1000.0).unit("1/s").doc("frame rate");
    s.real("exposure_s", 0.003).range(1e-5, 0.1).unit("s").doc("exposure = LED flash (§5.2.2.2)");
    s.integer("blur_samples", 6).range(1, 64).doc("instants over the exposure (1: no motion blur)");
    s.choice("pixel_format", "bayer_rggb8", {"bayer_rggb8", "rgb8"}).doc("output pixel format");
    s.real("emission_exponent", 0.5)
        .range(0.0, 10.0)
        .doc("LED radiation pattern cos(angle)^exponent (1: Lambertian)");
    s.real("brightness_dn", 240.0)
        .range(1.0, 10000.0)
        .unit("DN")
        .doc("peak of a frontal primary-colour LED at 3000 mm");
    s.real("psf_sigma_px", 1.1).range(0.3, 10.0).unit("px").doc("optical PSF standard deviation");
    s.real("black_level_dn", 3.0).range(0.0, 100.0).unit("DN").doc("dark level");
    s.real("read_noise_dn", 1.2).range(0.0, 50.0).unit("DN").doc("read noise standard deviation");
    s.real("gain_e_per_dn", 6.0)
        .range(0.01, 1000.0)
        .unit("e-/DN")
        .doc("shot noise: var = signal / gain");
    s.boolean("noise", true).doc("false: no shot or read noise (black level and rounding stay)");
    s.real("led_spread", 0.08).range(0.0, 0.9).doc("relative brightness spread between LEDs");
    s.real("led_position_error_mm", 0.0)
        .range(0.0, 10.0)
        .unit("mm")
        .doc(
            "marker build tolerance: each LED sits off its file position by a seeded offset "
            "(per axis, standard deviation); truth pixels follow the real LED");
    s.real("camera_colour_spread", 0.05)
        .range(0.0, 0.5)
        .doc("per-camera channel gain spread: each camera sees slightly different hues (§5.2.2.1)");
    s.real("yellow_as_red_rate", 0.045)
        .range(0.0, 1.0)
        .doc("share of yellow clusters whose red chip dominates (thesis Table 5.3: 4.5 %)");
    s.real("body_radius_ratio", 0.8)
        .range(0.0, 0.999)
        .doc("marker body sphere hiding LEDs, as a share of the LED sphere radius");
    s.integer("lamp_spots", 0).range(0, 100).doc("fluorescent lamp streaks per camera");
    s.integer("hot_pixels", 0).range(0, 100000).doc("hot pixels per camera");
    s.strings("occlusions", {})
        .doc("camera:t0-t1 intervals (s) in which the operator hides the marker");
    s.integer("seed", 1).doc("seed of every random choice (noise, crosstalk, lamps, jitter)");
    s.integer("samples_per_pose", 10)
        .range(1, 1000)
        .doc("grid/orientations: frames per still pose");
    s.optional("write_calibration", mimic::ParamType::path)
        .doc("write the true rig calibration (OpenCV YAML) to this file at start");
  }

  explicit SyntheticRig(const mimic::StageContext& ctx)
      : rig_(ctx.resource<mimic::RigCalibration>("rig")),
        marker_(ctx.resource<mimic::MarkerModel>("marker")),
        renderer_(*rig_, *marker_, config(ctx)) {
    const auto& p = ctx.params;
    mimic::sim::ScenarioOptions o;
    o.fps = p.real("fps");
    o.seed = static_cast<uint64_t>(p.integer("seed"));
    o.samples_per_pose = static_cast<int>(p.integer("samples_per_pose"));
    o.colour_count = static_cast<int>(marker_->colours.size());
    scenario_ = mimic::sim::make_scenario(p.string("scenario"), o,
                                          p.has("poses") ? p.string("poses") : std::string());
    count_ = scenario_.frame_t_s.size();
    if (p.integer("frame_count") > 0)
      count_ = std::min(count_, static_cast<size_t>(p.integer("frame_count")));
    exposure_s_ = p.real("exposure_s");
    blur_ = static_cast<int>(p.integer("blur_samples"));
    if (p.has("write_calibration"))
      mimic::write_rig_calibration(*rig_, p.string("write_calibration"));
  }

  bool produce(mimic::Emitter& out) override {
    if (next_ >= count_) return false;
    const double t = scenario_.frame_t_s[next_];
    const int64_t frame = scenario_.frame_index[next_];
    // I/O events up to this trigger instant; after the last frame, those within its period.
    const double horizon = next_ + 1 < count_ ? t : t + 1.0 / 25.0;
    while (event_ < scenario_.events.size() && scenario_.events[event_].t_s <= horizon) {
      out.emit("io", mimic::Packet::make(scenario_.events[event_], frame, t));
      ++event_;
    }
    // The truth is the pose at mid-exposure, where the centroid of a motion-blurred spot lies.
    const mimic::sim::Pose mid = scenario_.pose_at(t + 0.5 * exposure_s_);
    std::vector<mimic::sim::Pose> samples;
    if (blur_ > 1)
      for (int k = 0; k < blur_; ++k)
        samples.push_back(scenario_.pose_at(t + (k + 0.5) / blur_ * exposure_s_));
    mimic::FrameSet frames;
    mimic::LedTruth truth;
    renderer_.render(frame, t, mid, samples, scenario_.lit_colour(t + 0.5 * exposure_s_), frames,
                     truth);
    mimic::MarkerPose pose;
    pose.frame = frame;
    pose.t_s = t;
    pose.position_mm = mid.position_mm;
    pose.orientation = mid.orientation;
    pose.status = mimic::PoseStatus::ok;
    for (const auto& cam : truth.cameras)
      for (const auto& l : cam) pose.leds_used += l.visible ? 1 : 0;
    out.emit("frames", mimic::Packet::make(std::move(frames), frame, t));
    out.emit("truth", mimic::Packet::make(pose, frame, t));
    out.emit("led_truth", mimic::Packet::make(std::move(truth), frame, t));
    ++next_;
    return true;
  }

 private:
  static mimic::sim::RenderConfig config(const mimic::StageContext& ctx) {
    const auto& p = ctx.params;
    mimic::sim::RenderConfig c;
    c.format = p.string("pixel_format") == "rgb8" ? mimic::PixelFormat::rgb8
                                                  : mimic::PixelFormat::bayer_rggb8;
    c.exposure_s = p.real("exposure_s");
    c.blur_samples = static_cast<int>(p.integer("blur_samples"));
    c.brightness_dn = p.real("brightness_dn");
    c.emission_exponent = p.real("emission_exponent");
    c.psf_sigma_px = p.real("psf_sigma_px");
    c.black_level_dn = p.real("black_level_dn");
    c.read_noise_dn = p.real("read_noise_dn");
    c.gain_e_per_dn = p.real("gain_e_per_dn");
    c.noise = p.boolean("noise");
    c.led_spread = p.real("led_spread");
    c.led_position_error_mm = p.real("led_position_error_mm");
    c.camera_colour_spread = p.real("camera_colour_spread");
    c.yellow_as_red_rate = p.real("yellow_as_red_rate");
    c.body_radius_ratio = p.real("body_radius_ratio");
    c.lamp_spots = static_cast<int>(p.integer("lamp_spots"));
    c.hot_pixels = static_cast<int>(p.integer("hot_pixels"));
    for (const auto& o : p.strings("occlusions"))
      c.occlusions.push_back(mimic::sim::parse_occlusion(o));
    c.seed = static_cast<uint64_t>(p.integer("seed"));
    return c;
  }

  std::shared_ptr<const mimic::RigCalibration> rig_;
  std::shared_ptr<const mimic::MarkerModel> marker_;
  mimic::sim::Renderer renderer_;
  mimic::sim::Scenario scenario_;
  size_t count_ = 0, next_ = 0, event_ = 0;
  double exposure_s_ = 0.003;
  int blur_ = 1;
};

}  // namespace

MIMIC_PLUGIN("synthetic_rig", "virtual sincrovision rig with ground truth (issue 3)") {
  registrar.add_stage<SyntheticRig>();
}
