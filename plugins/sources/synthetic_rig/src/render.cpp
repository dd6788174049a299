// Synthetic sincrovision image formation. See render.hpp for the model.
#include "mimic/synthetic_rig/render.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace mimic::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRefDistanceMm = 3000.0;
constexpr double kRimDeg = 1.0;  // the housing rim dims an LED over the degree around its cone edge

uint64_t splitmix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

uint64_t mix(uint64_t a, uint64_t b, uint64_t c = 0, uint64_t d = 0) {
  return splitmix(splitmix(splitmix(splitmix(a) ^ b) ^ c) ^ d);
}

// Camera RGB response to each LED colour, relative to the primary channel (spectral overlap of the
// LED lines with the Bayer filters). Secondary colours drive each chip at about half current, so
// that a secondary LED is about as bright as a primary one (thesis §4.3.1.3).
Eigen::Vector3f response_for(const std::string& name, double hue_mid_deg) {
  if (name == "red") return {1.0f, 0.07f, 0.02f};
  if (name == "green") return {0.10f, 1.0f, 0.24f};
  if (name == "blue") return {0.04f, 0.22f, 1.0f};
  if (name == "yellow") return {0.56f, 0.50f, 0.03f};
  if (name == "purple") return {0.52f, 0.04f, 0.55f};
  if (name == "white") return {0.6f, 0.6f, 0.6f};
  // Another marker's colour: from the middle of its default hue class (eq. 4.4 inverted on the
  // maximum-chroma hexagon).
  const double h = std::fmod(std::fmod(hue_mid_deg, 360.0) + 360.0, 360.0) / 60.0;
  const double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
  Eigen::Vector3f rgb;
  if (h < 1)
    rgb = {1, float(x), 0};
  else if (h < 2)
    rgb = {float(x), 1, 0};
  else if (h < 3)
    rgb = {0, 1, float(x)};
  else if (h < 4)
    rgb = {0, float(x), 1};
  else if (h < 5)
    rgb = {float(x), 0, 1};
  else
    rgb = {1, 0, float(x)};
  return rgb / std::max(1.0f, rgb.sum() * 0.9f) + Eigen::Vector3f::Constant(0.03f);
}

double hue_mid(const MarkerColour& c) {
  double lo = c.hue_min_deg, hi = c.hue_max_deg;
  if (hi < lo) hi += 360.0;
  return 0.5 * (lo + hi);
}

inline int bayer_channel(int x, int y) { return (y & 1) ? ((x & 1) ? 2 : 1) : ((x & 1) ? 1 : 0); }

inline double phi(double z) { return 0.5 * std::erfc(-z * 0.70710678118654752); }

}  // namespace

MarkerModel calibration_led(const std::string& colour, double led_radius_mm) {
  MarkerModel m;
  m.name = "calibration_led";
  m.radius_mm = 0.0;
  m.emission_half_angle_deg = 180.0;
  m.led_radius_mm = led_radius_mm;
  m.colours.push_back({colour, 0.0, 360.0});
  MarkerLed led;
  led.id = 1;
  m.leds.push_back(led);
  return m;
}

Occlusion parse_occlusion(const std::string& text) {
  Occlusion o;
  const auto colon = text.find(':');
  const auto dash = text.find('-', colon == std::string::npos ? 0 : colon + 1);
  try {
    if (colon == std::string::npos || dash == std::string::npos) throw std::invalid_argument("");
    size_t used = 0;
    o.camera = std::stoi(text.substr(0, colon), &used);
    o.t0_s = std::stod(text.substr(colon + 1, dash - colon - 1));
    o.t1_s = std::stod(text.substr(dash + 1));
  } catch (const std::exception&) {
    throw std::runtime_error("occlusion '" + text + "' is not camera:t0-t1 (e.g. 1:10.5-12)");
  }
  if (o.camera < 0 || !(o.t1_s >= o.t0_s))
    throw std::runtime_error("occlusion '" + text + "': camera must be >= 0 and t1 >= t0");
  return o;
}

Renderer::Renderer(const RigCalibration& rig, const MarkerModel& marker, const RenderConfig& config)
    : rig_(rig), marker_(marker), cfg_(config) {
  if (rig_.cameras.empty())
    throw std::runtime_error("synthetic rig: the calibration has no camera");
  if (rig_.image_width <= 0 || rig_.image_height <= 0 || rig_.image_width > 16384 ||
      rig_.image_height > 16384)
    throw std::runtime_error("synthetic rig: image size " + std::to_string(rig_.image_width) + "x" +
                             std::to_string(rig_.image_height) + " is not renderable");
  if (cfg_.format != PixelFormat::bayer_rggb8 && cfg_.format != PixelFormat::rgb8)
    throw std::runtime_error("synthetic rig renders bayer_rggb8 or rgb8 only");
  for (const auto& o : cfg_.occlusions)
    if (o.camera >= static_cast<int>(rig_.cameras.size()))
      throw std::runtime_error("synthetic rig: occlusion names camera " + std::to_string(o.camera) +
                               ", but the rig has " + std::to_string(rig_.cameras.size()));
  cfg_.blur_samples = std::clamp(cfg_.blur_samples, 1, 64);
  yellow_ = marker_.colour_index("yellow");
  for (const auto& c : marker_.colours) responses_.push_back(response_for(c.name, hue_mid(c)));
  // Yellow with the red chip dominating: hue ~10 deg, inside the red class.
  yellow_crosstalk_ = {0.66f, 0.16f, 0.03f};
  for (size_t i = 0; i < marker_.leds.size(); ++i) {
    const double u = (mix(cfg_.seed, 0x1ED, i) >> 11) * (1.0 / 9007199254740992.0);
    led_gain_.push_back(1.0 + cfg_.led_spread * (2.0 * u - 1.0));
    // Build tolerance: where the LED really sits differs from the marker file by a seeded
    // offset (normal, `led_position_error_mm` per axis). Rendering and truth use the real spot.
    std::mt19937_64 r(mix(cfg_.seed, 0x9051, i));
    std::normal_distribution<double> g(0.0, 1.0);
    const Eigen::Vector3d off(g(r), g(r), g(r));
    led_position_.push_back(marker_.leds[i].position_mm + cfg_.led_position_error_mm * off);
  }
  const int w = rig_.image_width, h = rig_.image_height;
  const int ch = channels(cfg_.format);
  // Background: black level + read noise, drawn once; each frame is a random slice of it.
  const size_t frame_bytes = static_cast<size_t>(w) * h * ch;
  noise_table_.resize((size_t{1} << 20) + frame_bytes);
  std::mt19937_64 rng(mix(cfg_.seed, 0xBAC));
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (auto& v : noise_table_) {
    const double x = cfg_.black_level_dn + (cfg_.noise ? cfg_.read_noise_dn * gauss(rng) : 0.0);
    v = static_cast<uint8_t>(std::clamp(std::lround(x), 0l, 255l));
  }
  cams_.resize(rig_.cameras.size());
  for (size_t c = 0; c < cams_.size(); ++c) {
    auto& cs = cams_[c];
    cs.signal.assign(static_cast<size_t>(w) * h * ch, 0.0f);
    std::mt19937_64 r(mix(cfg_.seed, 0x1A3F, c));
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < cfg_.lamp_spots; ++k) {
      Lamp l;
      const Eigen::Vector2d centre(u(r) * w, u(r) * h);
      const double len = 60.0 + 80.0 * u(r), ang = kPi * u(r);
      const Eigen::Vector2d d(std::cos(ang), std::sin(ang));
      l.a = centre - 0.5 * len * d;
      l.b = centre + 0.5 * len * d;
      l.sigma = 2.0 + 1.5 * u(r);
      l.peak_dn = 90.0 + 90.0 * u(r);
      l.phase = u(r);
      cs.lamps.push_back(l);
    }
    // Each camera's own colour balance (sensor and white balance): the reason why the thesis
    // calibrates the hue classes per camera (§4.3.1.3, §5.2.2.1).
    for (int k = 0; k < 3; ++k)
      cs.white_balance[k] =
          static_cast<float>(1.0 + cfg_.camera_colour_spread * (2.0 * u(r) - 1.0));
    for (int k = 0; k < cfg_.hot_pixels; ++k)
      cs.hot.push_back({static_cast<int>(u(r) * w) % w, static_cast<int>(u(r) * h) % h});
  }
}

double Renderer::uniform_hash(uint64_t a, uint64_t b, uint64_t c, uint64_t d) const {
  return (mix(cfg_.seed ^ a, b, c, d) >> 11) * (1.0 / 9007199254740992.0);
}

Eigen::Vector3f Renderer::colour_response(int colour, bool crosstalk) const {
  if (crosstalk) return yellow_crosstalk_;
  return responses_[static_cast<size_t>(colour)];
}

void Renderer::add_spot(CameraState& cs, int cam, const Spot& s) {
  const int w = rig_.image_width, h = rig_.image_height;
  // Far outside the image (a point grazing the camera plane projects anywhere): nothing to draw,
  // and the integer window below must not overflow.
  if (!(s.centre.x() > -100.0 && s.centre.y() > -100.0 && s.centre.x() < w + 100.0 &&
        s.centre.y() < h + 100.0))
    return;
  const double sigma = std::clamp(s.sigma, 0.3, 18.0);  // the window arrays hold 160 px
  const int half = static_cast<int>(std::ceil(4.0 * sigma)) + 1;
  const int cx = static_cast<int>(std::lround(s.centre.x())),
            cy = static_cast<int>(std::lround(s.centre.y()));
  const int x0 = std::max(0, cx - half), x1 = std::min(w, cx + half + 1);
  const int y0 = std::max(0, cy - half), y1 = std::min(h, cy + half + 1);
  if (x0 >= x1 || y0 >= y1) return;
  (void)cam;
  // The Gaussian integrated over each pixel's area: separable erf differences, so that the
  // brightness-weighted centroid of the noise-free spot is the true centre.
  float gx[160], gy[160];
  const double inv = 1.0 / sigma;
  for (int x = x0; x < x1; ++x)
    gx[x - x0] = static_cast<float>(phi((x + 0.5 - s.centre.x()) * inv) -
                                    phi((x - 0.5 - s.centre.x()) * inv));
  for (int y = y0; y < y1; ++y)
    gy[y - y0] = static_cast<float>(phi((y + 0.5 - s.centre.y()) * inv) -
                                    phi((y - 0.5 - s.centre.y()) * inv));
  const float flux = static_cast<float>(s.flux_dn);
  if (cfg_.format == PixelFormat::bayer_rggb8) {
    for (int y = y0; y < y1; ++y) {
      float* row = cs.signal.data() + static_cast<size_t>(y) * w;
      const float fy = flux * gy[y - y0];
      for (int x = x0; x < x1; ++x) row[x] += fy * gx[x - x0] * s.rgb[bayer_channel(x, y)];
    }
  } else {
    for (int y = y0; y < y1; ++y) {
      float* row = cs.signal.data() + static_cast<size_t>(y) * w * 3;
      const float fy = flux * gy[y - y0];
      for (int x = x0; x < x1; ++x) {
        const float g = fy * gx[x - x0];
        row[3 * x] += g * s.rgb[0];
        row[3 * x + 1] += g * s.rgb[1];
        row[3 * x + 2] += g * s.rgb[2];
      }
    }
  }
  cs.touched.push_back({x0, y0, x1, y1});
}

void Renderer::add_lamp(CameraState& cs, int cam, const Lamp& l, double t_s) {
  (void)cam;
  const int w = rig_.image_width, h = rig_.image_height;
  // Fluorescent tubes flicker at twice the mains frequency; a 3 ms exposure catches a phase of it.
  const double flicker = 0.35 + 0.65 * std::pow(std::sin(kPi * (100.0 * t_s + l.phase)), 2);
  const double reach = 4.0 * l.sigma;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min(l.a.x(), l.b.x()) - reach)));
  const int x1 = std::min(w, static_cast<int>(std::ceil(std::max(l.a.x(), l.b.x()) + reach)) + 1);
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min(l.a.y(), l.b.y()) - reach)));
  const int y1 = std::min(h, static_cast<int>(std::ceil(std::max(l.a.y(), l.b.y()) + reach)) + 1);
  if (x0 >= x1 || y0 >= y1) return;
  const Eigen::Vector2d ab = l.b - l.a;
  const double len2 = ab.squaredNorm();
  const Eigen::Vector3f rgb(1.0f, 0.93f, 0.80f);
  const int ch = channels(cfg_.format);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const Eigen::Vector2d p(x, y);
      const double tau = std::clamp((p - l.a).dot(ab) / len2, 0.0, 1.0);
      const double d2 = (p - (l.a + tau * ab)).squaredNorm();
      if (d2 > reach * reach) continue;
      const float g =
          static_cast<float>(l.peak_dn * flicker * std::exp(-0.5 * d2 / (l.sigma * l.sigma)));
      float* px = cs.signal.data() + (static_cast<size_t>(y) * w + x) * ch;
      if (ch == 1)
        px[0] += g * rgb[bayer_channel(x, y)];
      else
        for (int k = 0; k < 3; ++k) px[k] += g * rgb[k];
    }
  cs.touched.push_back({x0, y0, x1, y1});
}

void Renderer::finish(CameraState& cs, int cam, Image& img, std::mt19937_64& rng) {
  (void)cam;
  const int w = rig_.image_width, ch = channels(cfg_.format);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double rn2 = cfg_.read_noise_dn * cfg_.read_noise_dn;
  for (const auto& r : cs.touched)
    for (int y = r[1]; y < r[3]; ++y) {
      float* sig = cs.signal.data() + static_cast<size_t>(y) * w * ch;
      uint8_t* out = img.row(y);
      for (int i = r[0] * ch; i < r[2] * ch; ++i) {
        const double s = sig[i];
        if (s == 0.0f) continue;  // untouched, or finished by an overlapping window
        sig[i] = 0.0f;
        if (s < 1e-3) continue;
        double v = cfg_.black_level_dn + s;
        if (cfg_.noise) v += std::sqrt(s / cfg_.gain_e_per_dn + rn2) * gauss(rng);
        out[i] = static_cast<uint8_t>(std::clamp(std::lround(v), 0l, 255l));
      }
    }
  cs.touched.clear();
  for (const auto& hp : cs.hot) {
    uint8_t* px = img.row(hp[1]) + static_cast<size_t>(hp[0]) * ch;
    for (int k = 0; k < ch; ++k) px[k] = 255;
  }
}

Renderer::CameraView Renderer::view_of(size_t c) const {
  CameraView v;
  v.index = static_cast<int>(c);
  v.cam = &rig_.cameras[c];
  v.centre = v.cam->centre_world_mm();
  v.f_px = 0.5 * (v.cam->K(0, 0) + v.cam->K(1, 1));
  // Flux of a frontal primary LED at 3000 mm: its peak is brightness_dn.
  const double sigma_ref = sigma_at(v, kRefDistanceMm);
  v.flux_ref = cfg_.brightness_dn * 2.0 * kPi * sigma_ref * sigma_ref;
  return v;
}

Renderer::LedSight Renderer::sight(const CameraView& v, const Pose& p, size_t i) const {
  LedSight s;
  s.x_world = p.orientation * led_position_[i] + p.position_mm;
  const Eigen::Vector3d to_cam = v.centre - s.x_world;
  s.dist_mm = to_cam.norm();
  if (cfg_.point_source) {
    s.rim = 1.0;
    return s;
  }
  const Eigen::Vector3d normal = p.orientation * marker_.leds[i].position_mm.normalized();
  s.angle_deg = std::acos(std::clamp(normal.dot(to_cam) / s.dist_mm, -1.0, 1.0)) * 180.0 / kPi;
  // The cone of the marker file: half brightness at emission_half_angle_deg, none beyond half a
  // degree past it.
  s.rim = std::clamp((marker_.emission_half_angle_deg - s.angle_deg) / kRimDeg + 0.5, 0.0, 1.0);
  const double body_r = cfg_.body_radius_ratio * marker_.radius_mm;
  if (s.rim > 0.0 && body_r > 0.0) {
    // Line of sight against the body sphere.
    const double tau =
        std::clamp((p.position_mm - s.x_world).dot(to_cam) / (s.dist_mm * s.dist_mm), 0.0, 1.0);
    if ((s.x_world + tau * to_cam - p.position_mm).norm() < body_r) s.rim = 0.0;
  }
  return s;
}

double Renderer::sigma_at(const CameraView& v, double dist_mm) const {
  const double emitter_px = v.f_px * marker_.led_radius_mm / dist_mm;
  return std::sqrt(cfg_.psf_sigma_px * cfg_.psf_sigma_px + 0.25 * emitter_px * emitter_px);
}

double Renderer::flux_at(const CameraView& v, size_t i, const LedSight& s) const {
  // Radiation pattern cos(angle)^m; a cone wider than 90 deg (an LED standing proud of the body)
  // stretches it so that it still reaches zero at the cone's edge. Inverse square in distance.
  const double stretch = 90.0 / std::max(90.0, marker_.emission_half_angle_deg);
  const double pattern = std::pow(std::max(0.0, std::cos(s.angle_deg * stretch * kPi / 180.0)),
                                  cfg_.emission_exponent);
  return v.flux_ref * led_gain_[i] * pattern * s.rim * (kRefDistanceMm / s.dist_mm) *
         (kRefDistanceMm / s.dist_mm);
}

void Renderer::fill_background(Image& img, std::mt19937_64& rng) const {
  const int ch = channels(cfg_.format);
  img.width = rig_.image_width;
  img.height = rig_.image_height;
  img.format = cfg_.format;
  img.stride_bytes = img.width * ch;
  // A random slice of the noise table (one copy, no zero-fill first).
  const size_t bytes = static_cast<size_t>(img.stride_bytes) * img.height;
  const size_t offset = rng() % (noise_table_.size() - bytes);
  img.pixels.assign(noise_table_.begin() + static_cast<std::ptrdiff_t>(offset),
                    noise_table_.begin() + static_cast<std::ptrdiff_t>(offset + bytes));
}

void Renderer::render_led(const CameraView& v, const LedFrame& f, size_t i, LedTruthPoint& t) {
  const MarkerLed& led = marker_.leds[i];
  const int w = rig_.image_width, h = rig_.image_height;
  t.led_id = led.id;
  t.led_index = static_cast<int>(i);
  t.colour = led.colour;
  t.lit = f.lit_colour < 0 || led.colour == f.lit_colour;
  t.occluded = f.occluded;
  const LedSight mid = sight(v, f.mid, i);
  t.viewing_angle_deg = mid.angle_deg;
  t.distance_mm = mid.dist_mm;
  t.facing =
      cfg_.point_source || (mid.angle_deg < marker_.emission_half_angle_deg && mid.rim > 0.0);
  t.sigma_px = sigma_at(v, mid.dist_mm);
  if (auto px = project(*v.cam, mid.x_world)) {
    t.projected = true;
    t.pixel = *px;
    t.in_image = px->x() >= -0.5 && px->y() >= -0.5 && px->x() < w - 0.5 && px->y() < h - 0.5;
  }
  t.crosstalk = static_cast<int>(led.colour) == yellow_ &&
                uniform_hash(0xC505, static_cast<uint64_t>(f.frame), static_cast<uint64_t>(v.index),
                             i) < cfg_.yellow_as_red_rate;
  t.visible = t.lit && t.facing && !t.occluded && t.in_image && t.projected;
  const Eigen::Vector3f rgb =
      colour_response(led.colour, t.crosstalk).cwiseProduct(cams_[v.index].white_balance);
  t.peak_dn = flux_at(v, i, mid) * rgb.maxCoeff() / (2.0 * kPi * t.sigma_px * t.sigma_px);
  t.nearest_px = std::numeric_limits<double>::infinity();
  if (!t.lit || f.occluded) return;
  // Motion blur: the exposure's instants, each with its share of the light.
  for (const Pose& p : *f.poses) {
    const LedSight at = sight(v, p, i);
    if (at.rim <= 0.0) continue;
    const auto px = project(*v.cam, at.x_world);
    if (!px) continue;
    Spot s;
    s.centre = *px;
    s.sigma = sigma_at(v, at.dist_mm);
    s.rgb = rgb;
    s.flux_dn = flux_at(v, i, at) / f.poses->size();
    add_spot(cams_[v.index], v.index, s);
    if (s.centre.x() > -4 * s.sigma && s.centre.y() > -4 * s.sigma &&
        s.centre.x() < w + 4 * s.sigma && s.centre.y() < h + 4 * s.sigma)
      t.drawn = true;
  }
}

void Renderer::mark_neighbours(std::vector<LedTruthPoint>& tr) {
  // Spots closer than 2.5 (sigma_a + sigma_b) merge into one cluster for any detector.
  for (size_t i = 0; i < tr.size(); ++i) {
    if (!tr[i].visible) continue;
    for (size_t j = 0; j < tr.size(); ++j) {
      if (i == j || !tr[j].drawn) continue;
      const double d = (tr[i].pixel - tr[j].pixel).norm();
      if (tr[j].visible) tr[i].nearest_px = std::min(tr[i].nearest_px, d);
      if (d < 2.5 * (tr[i].sigma_px + tr[j].sigma_px)) tr[i].overlapping = true;
    }
  }
}

void Renderer::render(int64_t frame, double t_s, const Pose& mid, const std::vector<Pose>& samples,
                      int lit_colour, FrameSet& frames, LedTruth& truth) {
  const size_t n_led = marker_.leds.size();
  frames.frame = frame;
  frames.t_s = t_s;
  frames.cameras.assign(rig_.cameras.size(), CameraFrame{});
  truth.frame = frame;
  truth.t_s = t_s;
  truth.cameras.assign(rig_.cameras.size(), std::vector<LedTruthPoint>(n_led));
  const std::vector<Pose> mid_only{mid};
  LedFrame f{frame, mid, samples.empty() ? &mid_only : &samples, lit_colour, false};

  for (size_t c = 0; c < rig_.cameras.size(); ++c) {
    const CameraView v = view_of(c);
    std::mt19937_64 rng(mix(cfg_.seed, 0xF7A3E, static_cast<uint64_t>(frame), c));
    Image& img = frames.cameras[c].image;
    fill_background(img, rng);
    f.occluded = false;
    for (const auto& o : cfg_.occlusions)
      if (o.camera == static_cast<int>(c) && t_s >= o.t0_s && t_s <= o.t1_s) f.occluded = true;
    for (size_t i = 0; i < n_led; ++i) render_led(v, f, i, truth.cameras[c][i]);
    mark_neighbours(truth.cameras[c]);
    for (const auto& l : cams_[c].lamps)
      add_lamp(cams_[c], static_cast<int>(c), l, t_s + 0.5 * cfg_.exposure_s);
    finish(cams_[c], static_cast<int>(c), img, rng);
  }
}

}  // namespace mimic::sim
