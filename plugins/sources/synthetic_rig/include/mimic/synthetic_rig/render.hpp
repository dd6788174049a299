// The synthetic rig's image formation: LED spots on a dark sincrovision frame,
// honest enough that detector and pose figures measured on it mean something.
//
// Per camera and LED, at each of `blur_samples` instants spread over the exposure:
//  - visibility: the LED is lit, the camera lies inside its emission cone (viewing angle to the
//    LED axis below the marker file's emission_half_angle_deg; the housing rim dims the LED over
//    the degree around that edge, to half at the edge itself), the line of sight does not cross the
//    marker body (a sphere of body_radius_ratio x the LED sphere radius; the LEDs sit on the flat
//    faces of the housing, so for cones up to 90 deg the cone test already implies this, but a
//    marker with wider cones relies on it), and no occlusion interval hides the camera;
//  - radiometry: flux ~ cos(viewing angle)^emission_exponent / distance^2 (0.5: a diffuser-capped
//    LED, broader than a Lambertian emitter; 1: Lambertian), scaled so that a
//    frontal LED of a primary colour at 3000 mm peaks at `brightness_dn`; per-LED spread of
//    +-`led_spread` (seeded); per-colour camera channel responses (with spectral crosstalk);
//  - geometry: a Gaussian PSF integrated over each pixel (erf differences), sigma^2 =
//    psf_sigma^2 + (projected emitter radius)^2 / 4, centred on project(camera, R x_marker + p).
// Then black level, shot noise (Poisson, as Gaussian with variance signal / gain) and read noise,
// rounding and saturation at 255; Bayer RGGB mosaic or full RGB. Yellow LEDs render with the red
// chip dominating (hue ~10 deg, reads as red) for a seeded `yellow_as_red_rate` share of
// (frame, camera, LED) triples (thesis Table 5.3: 4.5 % of yellow clusters). Optional fluorescent
// lamp streaks (100 Hz flicker), hot pixels and occlusion intervals.
// A point source (`point_source`, the calibration LED of thesis §4.2) radiates equally in every
// direction and has no body: it is visible whenever it projects into the image.
// Only windows around spots are computed; the background comes from a pre-drawn noise table.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "mimic/marker_model.hpp"
#include "mimic/packets/frames.hpp"
#include "mimic/packets/led_truth.hpp"
#include "mimic/rig_calibration.hpp"
#include "mimic/synthetic_rig/scenario.hpp"

namespace mimic::sim {

struct Occlusion {
  int camera = 0;
  double t0_s = 0.0, t1_s = 0.0;
};
// "camera:t0-t1", e.g. "1:10.5-12" (seconds); throws std::runtime_error on a bad string.
Occlusion parse_occlusion(const std::string& text);

struct RenderConfig {
  PixelFormat format = PixelFormat::bayer_rggb8;
  double exposure_s = 0.003;       // thesis §5.2.2.2: 3 ms
  int blur_samples = 6;            // instants over the exposure (1 = no motion blur)
  double brightness_dn = 240.0;    // peak of a frontal primary LED at 3000 mm
  double emission_exponent = 0.5;  // radiation pattern cos(angle)^exponent
  double psf_sigma_px = 1.1;       // optics and focus
  double black_level_dn = 3.0;
  double read_noise_dn = 1.2;
  double gain_e_per_dn = 6.0;          // shot noise: variance = signal / gain
  bool noise = true;                   // false: noise-free (black level and rounding stay)
  double led_spread = 0.08;            // relative brightness spread between LEDs
  double led_position_error_mm = 0.0;  // build tolerance: seeded offset of each LED from the file
  double camera_colour_spread =
      0.05;  // per-camera, per-channel gain spread (hue differs by camera)
  double yellow_as_red_rate = 0.045;
  double body_radius_ratio = 0.8;
  int lamp_spots = 0;  // per camera
  int hot_pixels = 0;  // per camera
  std::vector<Occlusion> occlusions;
  uint64_t seed = 1;
  bool point_source = false;  // LEDs radiate in every direction, no body (a calibration LED)
};

// The calibration grid's "marker": one LED of the given colour (white, red, green, blue, ...) at
// the origin of the tool, led_radius_mm its emitting radius; render it with point_source = true.
MarkerModel calibration_led(const std::string& colour, double led_radius_mm);

class Renderer {
 public:
  Renderer(const RigCalibration& rig, const MarkerModel& marker, const RenderConfig& config);

  // Renders one synchronised capture. `mid` is the pose at mid-exposure (the truth), `samples`
  // the poses spread over the exposure (empty: `mid` only); `lit_colour` -1 for all LEDs.
  void render(int64_t frame, double t_s, const Pose& mid, const std::vector<Pose>& samples,
              int lit_colour, FrameSet& frames, LedTruth& truth);

  const RenderConfig& config() const { return cfg_; }

 private:
  struct Spot {
    Eigen::Vector2d centre;
    double flux_dn = 0.0;  // total over the spot, of a unit channel response
    double sigma = 1.0;
    Eigen::Vector3f rgb = Eigen::Vector3f::Ones();  // channel response
  };
  struct Lamp {
    Eigen::Vector2d a, b;  // segment ends, px
    double sigma = 2.0, peak_dn = 100.0, phase = 0.0;
  };
  struct CameraState {
    std::vector<float> signal;  // accumulated signal, channels() floats per pixel, kept zero
    std::vector<std::array<int, 4>> touched;  // x0 y0 x1 y1 (exclusive) windows to finish
    std::vector<Lamp> lamps;
    std::vector<std::array<int, 2>> hot;
    Eigen::Vector3f white_balance = Eigen::Vector3f::Ones();  // per-channel gain of this camera
  };

  // One camera as the radiometry sees it.
  struct CameraView {
    int index = 0;
    const CameraModel* cam = nullptr;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // world, mm
    double f_px = 0.0;
    double flux_ref = 0.0;  // total flux of a frontal primary LED at 3000 mm
  };
  // One LED seen from a camera at one pose; rim 0 = hidden (outside its cone, behind the body).
  struct LedSight {
    Eigen::Vector3d x_world = Eigen::Vector3d::Zero();
    double angle_deg = 0.0, dist_mm = 0.0, rim = 0.0;
  };
  // What every LED of one frame set shares.
  struct LedFrame {
    int64_t frame = 0;
    Pose mid;
    const std::vector<Pose>* poses = nullptr;  // the exposure's instants
    int lit_colour = -1;
    bool occluded = false;  // the camera being rendered
  };

  CameraView view_of(size_t camera) const;
  LedSight sight(const CameraView& v, const Pose& p, size_t led) const;
  double sigma_at(const CameraView& v, double dist_mm) const;
  double flux_at(const CameraView& v, size_t led, const LedSight& s) const;
  void fill_background(Image& img, std::mt19937_64& rng) const;
  void render_led(const CameraView& v, const LedFrame& f, size_t led, LedTruthPoint& t);
  static void mark_neighbours(std::vector<LedTruthPoint>& truth);
  void add_spot(CameraState& cs, int cam, const Spot& s);
  void add_lamp(CameraState& cs, int cam, const Lamp& l, double t_s);
  void finish(CameraState& cs, int cam, Image& img, std::mt19937_64& rng);
  Eigen::Vector3f colour_response(int colour, bool crosstalk) const;
  double uniform_hash(uint64_t a, uint64_t b, uint64_t c, uint64_t d) const;

  RigCalibration rig_;
  MarkerModel marker_;
  RenderConfig cfg_;
  int yellow_ = -1;
  std::vector<double> led_gain_;
  std::vector<Eigen::Vector3d> led_position_;  // marker frame, with the build tolerance
  std::vector<Eigen::Vector3f> responses_;
  Eigen::Vector3f yellow_crosstalk_;
  std::vector<CameraState> cams_;
  std::vector<uint8_t> noise_table_;
};

}  // namespace mimic::sim
