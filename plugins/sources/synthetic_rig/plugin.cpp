// synthetic_rig: the virtual demonstrator. A thin adapter from the options onto
// <mimic/synthetic_rig/scenario.hpp> (the scripted demonstration) and
// <mimic/synthetic_rig/render.hpp> (image formation).
//
// The rig it renders from is its `rig` parameter: the true cell. Tracking stages read their own
// `rig`; a pipeline that declares the true cell as a second resource (e.g. `true_rig`) and gives
// `source: {rig: true_rig}` renders from it while tracking reads an estimated calibration. Without
// that, both name the resource `rig` and the renderer's truth is what tracking reads.
#include <mimic/calibration_grid.hpp>
#include <mimic/marker_model.hpp>
#include <mimic/packets/frames.hpp>
#include <mimic/packets/io_event.hpp>
#include <mimic/packets/led_truth.hpp>
#include <mimic/packets/pose.hpp>
#include <mimic/plugin.hpp>
#include <mimic/rig_calibration.hpp>
#include <mimic/robot_cell.hpp>
#include <mimic/synthetic_rig/render.hpp>
#include <mimic/synthetic_rig/scenario.hpp>
#include <mimic/trajectory_io.hpp>
#include <optional>

namespace {

std::vector<double> as_list(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// The stage's parameters; the member initialisers are the defaults.
struct SyntheticRigOptions {
  std::string scenario = "spray";
  std::optional<std::string> poses;
  int64_t frame_count = 0;
  double fps = 25.0;
  double exposure_s = 0.003;
  int64_t blur_samples = 6;
  std::string pixel_format = "bayer_rggb8";
  double emission_exponent = 0.5;
  double brightness_dn = 240.0;
  double psf_sigma_px = 1.1;
  double black_level_dn = 3.0;
  double read_noise_dn = 1.2;
  double gain_e_per_dn = 6.0;
  bool noise = true;
  bool live = false;
  double led_spread = 0.08;
  double led_position_error_mm = 0.0;
  double camera_colour_spread = 0.05;
  double yellow_as_red_rate = 0.045;
  double body_radius_ratio = 0.8;
  int64_t lamp_spots = 0;
  int64_t hot_pixels = 0;
  std::vector<std::string> occlusions;
  int64_t seed = 1;
  int64_t samples_per_pose = 10;
  std::optional<std::string> write_calibration;
  // calibration_grid
  std::vector<double> grid_min_mm = as_list(mimic::RobotCell{}.workspace_min_mm);
  std::vector<double> grid_max_mm = as_list(mimic::RobotCell{}.workspace_max_mm);
  double grid_spacing_mm = 100.0;
  double robot_noise_mm = 0.1;
  std::string calibration_led = "white";
  std::optional<std::string> write_grid;
};

Eigen::Vector3d vector3(const std::vector<double>& v, const char* name) {
  if (v.size() != 3)
    throw std::runtime_error(std::string("synthetic_rig: ") + name +
                             " needs 3 values (x y z), got " + std::to_string(v.size()));
  return {v[0], v[1], v[2]};
}

mimic::sim::ScenarioOptions scenario_options(const SyntheticRigOptions& o, int colour_count) {
  mimic::sim::ScenarioOptions s;
  s.fps = o.fps;
  s.seed = static_cast<uint64_t>(o.seed);
  s.samples_per_pose = static_cast<int>(o.samples_per_pose);
  s.colour_count = colour_count;
  s.grid_min_mm = vector3(o.grid_min_mm, "grid_min_mm");
  s.grid_max_mm = vector3(o.grid_max_mm, "grid_max_mm");
  s.grid_spacing_mm = o.grid_spacing_mm;
  s.robot_noise_mm = o.robot_noise_mm;
  return s;
}

mimic::sim::RenderConfig render_config(const SyntheticRigOptions& o) {
  mimic::sim::RenderConfig c;
  c.format = o.pixel_format == "rgb8" ? mimic::PixelFormat::rgb8 : mimic::PixelFormat::bayer_rggb8;
  c.exposure_s = o.exposure_s;
  c.blur_samples = static_cast<int>(o.blur_samples);
  c.brightness_dn = o.brightness_dn;
  c.emission_exponent = o.emission_exponent;
  c.psf_sigma_px = o.psf_sigma_px;
  c.black_level_dn = o.black_level_dn;
  c.read_noise_dn = o.read_noise_dn;
  c.gain_e_per_dn = o.gain_e_per_dn;
  c.noise = o.noise;
  c.led_spread = o.led_spread;
  c.led_position_error_mm = o.led_position_error_mm;
  c.camera_colour_spread = o.camera_colour_spread;
  c.yellow_as_red_rate = o.yellow_as_red_rate;
  c.body_radius_ratio = o.body_radius_ratio;
  c.lamp_spots = static_cast<int>(o.lamp_spots);
  c.hot_pixels = static_cast<int>(o.hot_pixels);
  for (const auto& text : o.occlusions) c.occlusions.push_back(mimic::sim::parse_occlusion(text));
  c.seed = static_cast<uint64_t>(o.seed);
  c.point_source = o.scenario == "calibration_grid";
  return c;
}

class SyntheticRig : public mimic::Source {
 public:
  using Options = SyntheticRigOptions;
  static void declare(mimic::StageSpec& s) {
    s.name("synthetic_rig")
        .doc(
            "virtual sincrovision rig: renders the marker along a scripted demonstration, with "
            "ground truth (thesis §3.3.4, §5.1, §5.2)");
    s.output<mimic::FrameSet>("frames", "rendered synchronised frames");
    s.output<mimic::MarkerPose>("truth", "the true marker pose at mid-exposure (status ok)");
    s.output<mimic::LedTruth>("led_truth", "true pixel and visibility of every LED per camera");
    s.output<mimic::IoEvent>("io", "spray trigger, turntable, lit colour");
    s.resource("rig", "rig_calibration").doc("the true rig geometry (any number of cameras)");
    s.resource("marker", "marker_model").doc("the marker to render");
    s.bind_choice(
         "scenario", &Options::scenario,
         {"spray", "grid", "orientations", "colour_calibration", "calibration_grid", "csv"})
        .doc(
            "the demonstration: thesis §5.2.4 spray pass, §5.2.3 grid and orientation sweeps, "
            "§5.2.2.1 colour calibration, §4.2 calibration grid (one LED carried by the robot), "
            "or poses from a CSV");
    s.bind_path("poses", &Options::poses)
        .doc("scenario csv: file with header frame,t,x,y,z,qw,qx,qy,qz (s, mm)");
    s.bind("frame_count", &Options::frame_count)
        .at_least(0)
        .doc("stop after this many frames (0: the whole scenario)");
    s.bind("fps", &Options::fps).range(0.1, 1000.0).unit("1/s").doc("frame rate");
    s.bind("exposure_s", &Options::exposure_s)
        .range(1e-5, 0.1)
        .unit("s")
        .doc("exposure = LED flash (§5.2.2.2)");
    s.bind("blur_samples", &Options::blur_samples)
        .range(1, 64)
        .doc("instants over the exposure (1: no motion blur)");
    s.bind_choice("pixel_format", &Options::pixel_format, {"bayer_rggb8", "rgb8"})
        .doc("output pixel format");
    s.bind("emission_exponent", &Options::emission_exponent)
        .range(0.0, 10.0)
        .doc("LED radiation pattern cos(angle)^exponent (1: Lambertian)");
    s.bind("brightness_dn", &Options::brightness_dn)
        .range(1.0, 10000.0)
        .unit("DN")
        .doc("peak of a frontal primary-colour LED at 3000 mm");
    s.bind("psf_sigma_px", &Options::psf_sigma_px)
        .range(0.3, 10.0)
        .unit("px")
        .doc("optical PSF standard deviation");
    s.bind("black_level_dn", &Options::black_level_dn)
        .range(0.0, 100.0)
        .unit("DN")
        .doc("dark level");
    s.bind("read_noise_dn", &Options::read_noise_dn)
        .range(0.0, 50.0)
        .unit("DN")
        .doc("read noise standard deviation");
    s.bind("gain_e_per_dn", &Options::gain_e_per_dn)
        .range(0.01, 1000.0)
        .unit("e-/DN")
        .doc("shot noise: var = signal / gain");
    s.bind("noise", &Options::noise)
        .doc("false: no shot or read noise (black level and rounding stay)");
    s.bind("live", &Options::live)
        .doc(
            "play the scenario as a live camera session: a stop request (Ctrl-C, the panel's "
            "Stop) ends the demonstration and every stage writes its outputs; false: a stop cuts "
            "the replay short and nothing final is written");
    s.bind("led_spread", &Options::led_spread)
        .range(0.0, 0.9)
        .doc("relative brightness spread between LEDs");
    s.bind("led_position_error_mm", &Options::led_position_error_mm)
        .range(0.0, 10.0)
        .unit("mm")
        .doc(
            "marker build tolerance: each LED sits off its file position by a seeded offset "
            "(per axis, standard deviation); truth pixels follow the real LED");
    s.bind("camera_colour_spread", &Options::camera_colour_spread)
        .range(0.0, 0.5)
        .doc("per-camera channel gain spread: each camera sees slightly different hues (§5.2.2.1)");
    s.bind("yellow_as_red_rate", &Options::yellow_as_red_rate)
        .range(0.0, 1.0)
        .doc("share of yellow clusters whose red chip dominates (thesis Table 5.3: 4.5 %)");
    s.bind("body_radius_ratio", &Options::body_radius_ratio)
        .range(0.0, 0.999)
        .doc("marker body sphere hiding LEDs, as a share of the LED sphere radius");
    s.bind("lamp_spots", &Options::lamp_spots)
        .range(0, 100)
        .doc("fluorescent lamp streaks per camera");
    s.bind("hot_pixels", &Options::hot_pixels).range(0, 100000).doc("hot pixels per camera");
    s.bind("occlusions", &Options::occlusions)
        .doc("camera:t0-t1 intervals (s) in which the operator hides the marker");
    s.bind("seed", &Options::seed)
        .doc("seed of every random choice (noise, crosstalk, lamps, jitter)");
    s.bind("samples_per_pose", &Options::samples_per_pose)
        .range(1, 1000)
        .doc("grid/orientations: frames per still pose");
    s.bind_path("write_calibration", &Options::write_calibration)
        .output()
        .doc("write the true rig calibration (OpenCV YAML) to this file at start");
    s.bind("grid_min_mm", &Options::grid_min_mm)
        .unit("mm")
        .doc(
            "calibration_grid: lowest corner x y z of the grid box, robot base frame (default: "
            "the robot resource's default workspace)");
    s.bind("grid_max_mm", &Options::grid_max_mm)
        .unit("mm")
        .doc("calibration_grid: highest corner x y z of the grid box, robot base frame");
    s.bind("grid_spacing_mm", &Options::grid_spacing_mm)
        .range(1.0, 10000.0)
        .unit("mm")
        .doc("calibration_grid: node spacing (default: 11 x 11 x 5 = 605 nodes)");
    s.bind("robot_noise_mm", &Options::robot_noise_mm)
        .range(0.0, 100.0)
        .unit("mm")
        .doc(
            "calibration_grid: robot positioning error (per axis, standard deviation, seeded): "
            "the LED is rendered at the node plus this error, grid.csv holds the node");
    s.bind_choice("calibration_led", &Options::calibration_led, {"white", "red", "green", "blue"})
        .doc(
            "calibration_grid: colour of the single LED the robot carries (a point source, seen "
            "from every direction; the marker resource is not rendered)");
    s.bind_path("write_grid", &Options::write_grid)
        .output()
        .doc(
            "calibration_grid: write grid.csv (frame,x,y,z: image index, node the robot "
            "reports, mm) to this file at start");
  }

  SyntheticRig(const mimic::StageContext& ctx, const Options& o)
      : rig_(ctx.resource<mimic::RigCalibration>("rig")),
        marker_(
            o.scenario == "calibration_grid"
                ? std::make_shared<const mimic::MarkerModel>(mimic::sim::calibration_led(
                      o.calibration_led, ctx.resource<mimic::MarkerModel>("marker")->led_radius_mm))
                : ctx.resource<mimic::MarkerModel>("marker")),
        renderer_(*rig_, *marker_, render_config(o)),
        scenario_(mimic::sim::make_scenario(
            o.scenario, scenario_options(o, static_cast<int>(marker_->colours.size())),
            o.poses.value_or(std::string()))),
        exposure_s_(o.exposure_s),
        blur_(static_cast<int>(o.blur_samples)),
        live_(o.live) {
    count_ = scenario_.frame_t_s.size();
    if (o.frame_count > 0) count_ = std::min(count_, static_cast<size_t>(o.frame_count));
    if (o.write_grid) {
      if (o.scenario != "calibration_grid")
        throw std::runtime_error("synthetic_rig: write_grid needs scenario calibration_grid, not " +
                                 o.scenario);
      // The nodes of the frames this run renders: frame k of grid.csv is image k of each camera.
      const std::vector<mimic::GridNode> nodes(scenario_.grid.begin(),
                                               scenario_.grid.begin() + static_cast<long>(count_));
      mimic::write_text_file(*o.write_grid, mimic::format_grid_csv(nodes));
    }
    if (o.write_calibration) mimic::write_rig_calibration(*rig_, *o.write_calibration);
  }

  bool live() const override { return live_; }

  bool produce(mimic::Emitter& out) override {
    if (next_ == 0) out.expect_frames(int64_t(count_));  // the progress line's total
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
    const std::vector<mimic::sim::Pose> samples =
        blur_ > 1 ? mimic::sim::exposure_poses(scenario_, t, exposure_s_, blur_)
                  : std::vector<mimic::sim::Pose>{};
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
  std::shared_ptr<const mimic::RigCalibration> rig_;
  std::shared_ptr<const mimic::MarkerModel> marker_;
  mimic::sim::Renderer renderer_;
  mimic::sim::Scenario scenario_;
  size_t count_ = 0, next_ = 0, event_ = 0;
  double exposure_s_ = 0.003;
  int blur_ = 1;
  bool live_ = false;
};

}  // namespace

MIMIC_PLUGIN("synthetic_rig", "virtual sincrovision rig with ground truth") {
  registrar.add_stage<SyntheticRig>();
}
