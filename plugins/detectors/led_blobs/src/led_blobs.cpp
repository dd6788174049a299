// LED cluster detection, thesis §4.3.1.3. See mimic/led_blobs/led_blobs.hpp for the contract.
//
// Speed: the sincrovision frame is almost entirely dark (thesis §3.3.4), so the pass is built
// around skipping darkness: a whole row is first tested 64 bytes at a time with SSE2 (max of the
// bytes against the smallest threshold); only rows with a bright byte are walked, again in blocks
// of 16 samples tested at once, and only bright blocks reach the scalar per-sample code. Runs are
// linked to the row above as they close (single pass, union-find over runs), and every cluster's
// sums are accumulated in integers while its run is open.
#include "mimic/led_blobs/led_blobs.hpp"

#include <emmintrin.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>

#include "mimic/text_format.hpp"

namespace mimic::led_blobs {

namespace {

// True when any of the n bytes is >= t (t in 1..255). SSE2 is part of x86-64, no dispatch needed.
inline bool any_at_least(const uint8_t* p, int n, uint8_t t) {
  int i = 0;
  __m128i m0 = _mm_setzero_si128(), m1 = m0, m2 = m0, m3 = m0;
  for (; i + 64 <= n; i += 64) {
    m0 = _mm_max_epu8(m0, _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i)));
    m1 = _mm_max_epu8(m1, _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i + 16)));
    m2 = _mm_max_epu8(m2, _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i + 32)));
    m3 = _mm_max_epu8(m3, _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i + 48)));
  }
  for (; i + 16 <= n; i += 16)
    m0 = _mm_max_epu8(m0, _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i)));
  __m128i m = _mm_max_epu8(_mm_max_epu8(m0, m1), _mm_max_epu8(m2, m3));
  // max >= t  <=>  saturating (max - (t - 1)) != 0
  __m128i over = _mm_subs_epu8(m, _mm_set1_epi8(static_cast<char>(t - 1)));
  if (_mm_movemask_epi8(_mm_cmpeq_epi8(over, _mm_setzero_si128())) != 0xFFFF) return true;
  for (; i < n; ++i)
    if (p[i] >= t) return true;
  return false;
}

// The open run's integer sums (exact; converted to double once per run).
struct RunAcc {
  int64_t w = 0, wx = 0, wy = 0, intensity = 0, r = 0, g = 0, b = 0;
  int samples = 0, peak = 0, active = 0, lit = 0;
};

// Shared single-pass clustering machinery: run bookkeeping, linking to the previous row, caps.
class Clusterer {
 public:
  Clusterer(Workspace& ws, const DetectorParams& p, int64_t max_bright)
      : ws_(ws), p_(p), max_bright_(max_bright) {
    ws_.prev.clear();
    ws_.cur.clear();
    ws_.parent.clear();
    ws_.stats.clear();
  }

  void begin_row() {
    ws_.cur.clear();
    j_ = 0;
  }
  void empty_row() { ws_.prev.clear(); }
  void end_row() { std::swap(ws_.prev, ws_.cur); }

  // Closes a run [x0, x1] (sample units) in row y (sample units) with its sums. Returns false when
  // a cap was hit and the image must be abandoned.
  bool close_run(int x0, int x1, int y, const RunAcc& a) {
    bright_ += a.samples;
    if (bright_ > max_bright_) {
      flooded_ = true;
      return false;
    }
    auto& prev = ws_.prev;
    // 8-connectivity: a run in the row above touches [x0 - 1, x1 + 1].
    while (j_ < prev.size() && prev[j_].x1 < x0 - 1) ++j_;
    int label = -1;
    for (size_t k = j_; k < prev.size() && prev[k].x0 <= x1 + 1; ++k) {
      int l = find(prev[k].label);
      if (label < 0)
        label = l;
      else if (l != label) {
        // Keep the older (smaller) label as root so clusters stay in scan order.
        if (l < label) std::swap(l, label);
        ws_.parent[l] = label;
      }
    }
    if (label < 0) {
      if (static_cast<int>(ws_.parent.size()) >= p_.max_clusters) {
        capped_ = true;
        return false;
      }
      label = static_cast<int>(ws_.parent.size());
      ws_.parent.push_back(label);
      ws_.stats.emplace_back();
    }
    ws_.cur.push_back({x0, x1, label});
    auto& s = ws_.stats[label];
    s.w += static_cast<double>(a.w);
    s.wx += static_cast<double>(a.wx);
    s.wy += static_cast<double>(a.wy);
    s.intensity += static_cast<double>(a.intensity);
    s.r += static_cast<double>(a.r);
    s.g += static_cast<double>(a.g);
    s.b += static_cast<double>(a.b);
    s.samples += a.samples;
    s.lit += a.lit;
    s.peak = std::max(s.peak, a.peak);
    s.active |= a.active;
    s.x0 = std::min(s.x0, x0);
    s.x1 = std::max(s.x1, x1);
    s.y0 = std::min(s.y0, y);
    s.y1 = std::max(s.y1, y);
    return true;
  }

  int find(int l) {
    auto& parent = ws_.parent;
    while (parent[l] != l) {
      parent[l] = parent[parent[l]];
      l = parent[l];
    }
    return l;
  }

  bool capped() const { return capped_; }
  bool flooded() const { return flooded_; }
  int64_t bright() const { return bright_; }

 private:
  Workspace& ws_;
  const DetectorParams& p_;
  int64_t max_bright_;
  int64_t bright_ = 0;
  size_t j_ = 0;
  bool capped_ = false, flooded_ = false;
};

// Pixel-interleaved images (rgb8, bgr8, mono8). Returns false when abandoned.
bool scan_interleaved(const Image& img, int bpp, int ro, int go, int bo, const DetectorParams& p,
                      Clusterer& c) {
  const int w = img.width, h = img.height;
  const int tr = p.threshold_r, tg = p.threshold_g, tb = p.threshold_b;
  const uint8_t tmin = static_cast<uint8_t>(bpp == 1 ? tr : std::min({tr, tg, tb}));
  constexpr int kBlock = 16;
  for (int y = 0; y < h; ++y) {
    const uint8_t* row = img.row(y);
    if (!any_at_least(row, w * bpp, tmin)) {
      c.empty_row();
      continue;
    }
    c.begin_row();
    bool open = false;
    int x0 = 0;
    RunAcc a;
    for (int bx = 0; bx < w; bx += kBlock) {
      const int n = std::min(kBlock, w - bx);
      if (!open && !any_at_least(row + bx * bpp, n * bpp, tmin)) continue;
      for (int x = bx; x < bx + n; ++x) {
        const uint8_t* px = row + x * bpp;
        int r, g, b;
        if (bpp == 1) {
          r = g = b = px[0];
        } else {
          r = px[ro];
          g = px[go];
          b = px[bo];
        }
        int wgt = 0, inten = 0, act = 0;
        if (bpp == 1) {
          if (r >= tr) {
            wgt = r - tr + 1;
            inten = r;
            act = 1;
          }
        } else {
          // Brightness from the active channels only (thesis §4.3.1.3); the centroid weight is
          // each active channel's excess over its threshold (+1), continuous at the threshold so
          // that a rim pixel crossing it does not make the centroid jump.
          if (r >= tr) wgt += r - tr + 1, inten += r, act |= 1;
          if (g >= tg) wgt += g - tg + 1, inten += g, act |= 2;
          if (b >= tb) wgt += b - tb + 1, inten += b, act |= 4;
        }
        if (wgt > 0) {
          if (!open) {
            open = true;
            x0 = x;
            a = RunAcc{};
          }
          a.w += wgt;
          a.wx += static_cast<int64_t>(wgt) * x;
          a.intensity += inten;
          a.r += r;
          a.g += g;
          a.b += b;
          a.samples += 1;
          a.lit += 1;
          a.active |= act;
          a.peak = std::max({a.peak, r, g, b});
        } else if (open) {
          open = false;
          a.wy = a.w * y;
          if (!c.close_run(x0, x - 1, y, a)) return false;
        }
      }
    }
    if (open) {
      a.wy = a.w * y;
      if (!c.close_run(x0, w - 1, y, a)) return false;
    }
    c.end_row();
  }
  return true;
}

// Bayer RGGB mosaic: 2x2 cells are the samples; centroid sums at full resolution with gains.
bool scan_bayer(const Image& img, const DetectorParams& p, Clusterer& c) {
  const int cw = img.width / 2, ch = img.height / 2;
  const int tr = p.threshold_r, tg = p.threshold_g, tb = p.threshold_b;
  const uint8_t tmin = static_cast<uint8_t>(std::min({tr, tg, tb}));
  constexpr int kBlock = 16;  // cells: 32 bytes of each of the two rows
  // Channel gains: the inverse of the channel's sampling density in the mosaic.
  constexpr int kGainRB = 4, kGainG = 2;
  for (int cy = 0; cy < ch; ++cy) {
    const uint8_t* r0 = img.row(2 * cy);
    const uint8_t* r1 = img.row(2 * cy + 1);
    if (!any_at_least(r0, 2 * cw, tmin) && !any_at_least(r1, 2 * cw, tmin)) {
      c.empty_row();
      continue;
    }
    c.begin_row();
    bool open = false;
    int x0 = 0;
    RunAcc a;
    int64_t w_row1 = 0;  // weight of the run's pixels in the odd row (for the y centroid)
    const int y0px = 2 * cy;
    auto close = [&](int x1) {
      a.wy = a.w * y0px + w_row1;
      return c.close_run(x0, x1, cy, a);
    };
    for (int bx = 0; bx < cw; bx += kBlock) {
      const int n = std::min(kBlock, cw - bx);
      if (!open && !any_at_least(r0 + 2 * bx, 2 * n, tmin) &&
          !any_at_least(r1 + 2 * bx, 2 * n, tmin))
        continue;
      for (int cx = bx; cx < bx + n; ++cx) {
        const int R = r0[2 * cx], G1 = r0[2 * cx + 1], G2 = r1[2 * cx], B = r1[2 * cx + 1];
        const int wr = R >= tr ? kGainRB * (R - tr + 1) : 0;
        const int wg1 = G1 >= tg ? kGainG * (G1 - tg + 1) : 0;
        const int wg2 = G2 >= tg ? kGainG * (G2 - tg + 1) : 0;
        const int wb = B >= tb ? kGainRB * (B - tb + 1) : 0;
        const int wgt = wr + wg1 + wg2 + wb;
        if (wgt > 0) {
          if (!open) {
            open = true;
            x0 = cx;
            a = RunAcc{};
            w_row1 = 0;
          }
          const int xl = 2 * cx;  // pixel column of R and G2; G1 and B are at xl + 1
          a.w += wgt;
          a.wx += static_cast<int64_t>(wr + wg2) * xl + static_cast<int64_t>(wg1 + wb) * (xl + 1);
          w_row1 += wg2 + wb;
          a.intensity += (wr ? kGainRB * R : 0) + (wg1 ? kGainG * G1 : 0) +
                         (wg2 ? kGainG * G2 : 0) + (wb ? kGainRB * B : 0);
          // The cell as one RGB sample (scale 2: 2R, G1 + G2, 2B); only ratios matter for hue.
          a.r += 2 * R;
          a.g += G1 + G2;
          a.b += 2 * B;
          a.samples += 1;
          a.lit += (wr > 0) + (wg1 > 0) + (wg2 > 0) + (wb > 0);
          a.active |= (wr ? 1 : 0) | (wg1 || wg2 ? 2 : 0) | (wb ? 4 : 0);
          a.peak = std::max({a.peak, R, G1, G2, B});
        } else if (open) {
          open = false;
          if (!close(cx - 1)) return false;
        }
      }
    }
    if (open && !close(cw - 1)) return false;
    c.end_row();
  }
  return true;
}

// A hot pixel inside or beside a spot: far brighter than every same-channel neighbour. A sampled
// Gaussian spot of sigma >= 1 px keeps its peak within e^0.5 = 1.6x of its brightest neighbour
// 1 px away (RGB), e^1 = 2.7x at sqrt(2) px (Bayer G, whose nearest G pixels are diagonal) and
// e^2 = 7.4x at 2 px (Bayer R and B), so 4x, 4x and 10x are safe.
bool is_impulse(const Image& img, int x, int y, int bpp, int offset, bool bayer, int val) {
  const bool green = bayer && ((x ^ y) & 1);
  const int d = bayer && !green ? 2 : 1;
  const int k = bayer && !green ? 10 : 4;
  int m = 0;
  auto look = [&](int dx, int dy) {
    const int xx = x + dx, yy = y + dy;
    if (xx < 0 || yy < 0 || xx >= img.width || yy >= img.height) return;
    m = std::max<int>(m, img.row(yy)[xx * bpp + offset]);
  };
  if (green) {
    look(1, 1), look(1, -1), look(-1, 1), look(-1, -1);
  } else {
    look(d, 0), look(-d, 0), look(0, d), look(0, -d);
  }
  return val > k * std::max(m, 4);
}

// The second, local pass (see DetectorParams::window_sigma_px): an iterated Gaussian-windowed
// centroid. With the window centred on the estimate, x <- sum(W I x) / sum(W I) has its fixed
// point at the centre of any symmetric spot, whatever the threshold, the background pedestal or
// the sampling pitch (the Bayer R and B lattices are 2 px apart), because the window's tails reach
// below the threshold where the thresholded centroid is cut off. Returns false when the window
// holds no light (the thresholded centroid then stands).
bool refine_centroid(const Image& img, const DetectorParams& p, const Workspace::Stats& s,
                     Blob& b) {
  const bool bayer = img.format == PixelFormat::bayer_rggb8;
  const int bpp = channels(img.format);
  int off[3] = {0, 1, 2};
  if (img.format == PixelFormat::bgr8) off[0] = 2, off[2] = 0;
  const int thr[3] = {p.threshold_r, p.threshold_g, p.threshold_b};
  // Bayer: 4 for R and B, 2 for G (inverse sampling density); RGB: 1.
  const double gain[3] = {bayer ? 4.0 : 1.0, bayer ? 2.0 : 1.0, bayer ? 4.0 : 1.0};
  const int scale = bayer ? 2 : 1;
  const int bx0 = s.x0 * scale, bx1 = s.x1 * scale + scale - 1;  // own box, pixels
  const int by0 = s.y0 * scale, by1 = s.y1 * scale + scale - 1;
  const int nch = bpp == 3 ? 3 : 1;
  const int active = img.format == PixelFormat::mono8 ? 1 : s.active;
  const double sw = p.window_sigma_px;
  const double inv2s2 = 1.0 / (2.0 * sw * sw);
  const int rad = static_cast<int>(std::ceil(3.0 * sw));
  double u = b.u_px, v = b.v_px;
  double wexp[64];  // Gaussian window factors along one axis (rad <= 31 by the parameter range)
  double wexpy[64];
  for (int it = 0; it < p.window_iterations; ++it) {
    const int cx = static_cast<int>(std::lround(u)), cy = static_cast<int>(std::lround(v));
    const int wx0 = std::max(0, cx - rad), wx1 = std::min(img.width - 1, cx + rad);
    const int wy0 = std::max(0, cy - rad), wy1 = std::min(img.height - 1, cy + rad);
    for (int x = wx0; x <= wx1; ++x) wexp[x - wx0] = std::exp(-(x - u) * (x - u) * inv2s2);
    for (int y = wy0; y <= wy1; ++y) wexpy[y - wy0] = std::exp(-(y - v) * (y - v) * inv2s2);
    double w = 0, wx = 0, wy = 0;
    for (int y = wy0; y <= wy1; ++y) {
      const uint8_t* row = img.row(y);
      const bool in_y = y >= by0 && y <= by1;
      for (int x = wx0; x <= wx1; ++x) {
        const bool inside = in_y && x >= bx0 && x <= bx1;
        double lx = 0;
        for (int k = 0; k < nch; ++k) {
          const int c =
              bayer ? ((y & 1) == 0 ? ((x & 1) == 0 ? 0 : 1) : ((x & 1) == 0 ? 1 : 2)) : k;
          if (!(active & (1 << c))) continue;
          const int val = row[x * bpp + (bpp == 3 ? off[c] : 0)];
          if (!inside && val >= thr[c]) continue;  // light of a neighbouring cluster
          if (val >= thr[c] && is_impulse(img, x, y, bpp, bayer ? 0 : off[c], bayer, val)) continue;
          lx += gain[c] * val;
        }
        const double wt = lx * wexp[x - wx0] * wexpy[y - wy0];
        w += wt;
        wx += wt * x;
        wy += wt * y;
      }
    }
    if (!(w > 0)) return false;
    const double nu = wx / w, nv = wy / w;
    const double step = std::hypot(nu - u, nv - v);
    u = nu;
    v = nv;
    if (step < 1e-3) break;
  }
  // A runaway estimate (noise only) keeps the thresholded centroid.
  if (u < bx0 - 0.5 || u > bx1 + 0.5 || v < by0 - 0.5 || v > by1 + 0.5) return false;
  b.u_px = u;
  b.v_px = v;
  return true;
}

// A single lit pixel: is it alone (hot pixel, speck), or the peak of a small spot?
bool is_hot_pixel(const Image& img, const DetectorParams& p, const Workspace::Stats& s) {
  const bool bayer = img.format == PixelFormat::bayer_rggb8;
  const int bpp = channels(img.format);
  // Pass 1 weighs only lit pixels: its centroid is that pixel.
  const int x = static_cast<int>(std::lround(s.wx / s.w)),
            y = static_cast<int>(std::lround(s.wy / s.w));
  int offset = 0;  // byte of the lit channel within the pixel
  if (bpp == 3) {
    const uint8_t* px = img.row(y) + 3 * x;
    offset = px[1] > px[offset] ? 1 : offset;
    offset = px[2] > px[offset] ? 2 : offset;
  }
  const int d = bayer ? 2 : 1;
  const int value = img.row(y)[x * bpp + offset];
  int sum = 0, n = 0;
  for (auto [dx, dy] : {std::pair{d, 0}, {-d, 0}, {0, d}, {0, -d}}) {
    const int xx = x + dx, yy = y + dy;
    if (xx < 0 || yy < 0 || xx >= img.width || yy >= img.height) continue;
    sum += img.row(yy)[xx * bpp + offset];
    ++n;
  }
  return n == 0 || sum < p.hot_pixel_ratio * value * n;
}

}  // namespace

double hue_deg(double r, double g, double b) {
  const double alpha = 0.5 * (2.0 * r - g - b);  // eq. 4.4
  const double beta = 0.5 * std::sqrt(3.0) * (g - b);
  if (alpha == 0.0 && beta == 0.0) return 0.0;
  double h = std::atan2(beta, alpha) * 180.0 / std::numbers::pi;
  if (h < 0.0) h += 360.0;
  if (h >= 360.0) h -= 360.0;
  return h;
}

double saturation(double r, double g, double b) {
  const double m = std::max({r, g, b});
  if (m <= 0.0) return 0.0;
  const double alpha = 0.5 * (2.0 * r - g - b), beta = 0.5 * std::sqrt(3.0) * (g - b);
  return std::sqrt(alpha * alpha + beta * beta) / m;
}

int classify_hue(double h, const std::vector<HueInterval>& classes) {
  int best = kUnknownColour;
  double best_d = 1e9;
  for (const auto& c : classes) {
    if (!hue_in_interval(h, c.min_deg, c.max_deg)) continue;
    const double d = hue_distance_deg(h, hue_interval_centre_deg(c.min_deg, c.max_deg));
    if (d < best_d) {
      best_d = d;
      best = c.colour;
    }
  }
  return best;
}

std::vector<HueInterval> classes_for_camera(const MarkerModel& marker, const RigCalibration* rig,
                                            int camera) {
  std::vector<HueInterval> out;
  if (rig && camera >= 0 && camera < static_cast<int>(rig->hue_classes.size()) &&
      !rig->hue_classes[camera].empty()) {
    for (const auto& hc : rig->hue_classes[camera]) {
      int idx = kUnknownColour;
      for (size_t i = 0; i < marker.colours.size(); ++i)
        if (marker.colours[i].name == hc.colour) idx = static_cast<int>(i);
      if (idx == kUnknownColour) {
        std::vector<std::string> names;
        for (const auto& c : marker.colours) names.push_back(c.name);
        throw std::runtime_error("rig calibration, camera " + std::to_string(camera) +
                                 ": hue class '" + hc.colour + "' is not a colour of marker '" +
                                 marker.name + "' (" + join(names) + ")");
      }
      out.push_back({idx, hc.hue_min_deg, hc.hue_max_deg});
    }
    return out;
  }
  for (size_t i = 0; i < marker.colours.size(); ++i)
    out.push_back(
        {static_cast<int>(i), marker.colours[i].hue_min_deg, marker.colours[i].hue_max_deg});
  return out;
}

namespace {

// Why the image cannot be scanned (empty: it can); a message for CameraBlobs::status.
std::string image_problem(const Image& img, const DetectorParams& p) {
  const int bpp = channels(img.format);
  if (bpp == 0) return "unknown pixel format " + std::to_string(static_cast<int>(img.format));
  if (img.width <= 0 || img.height <= 0)
    return "empty image (" + std::to_string(img.width) + "x" + std::to_string(img.height) + ")";
  if (img.format == PixelFormat::bayer_rggb8 && (img.width < 2 || img.height < 2))
    return "Bayer image of " + std::to_string(img.width) + "x" + std::to_string(img.height) +
           " holds no complete 2x2 cell";
  if (static_cast<int64_t>(img.stride_bytes) < static_cast<int64_t>(img.width) * bpp)
    return "row stride of " + std::to_string(img.stride_bytes) + " bytes is less than width " +
           std::to_string(img.width) + " x " + std::to_string(bpp) + " channel(s) of " +
           to_string(img.format) + ": wrong channel count for the format";
  const int64_t needed =
      static_cast<int64_t>(img.stride_bytes) * (img.height - 1) + int64_t{img.width} * bpp;
  if (static_cast<int64_t>(img.pixels.size()) < needed)
    return "pixel buffer of " + std::to_string(img.pixels.size()) + " bytes is smaller than " +
           std::to_string(needed) + " bytes needed for " + std::to_string(img.width) + "x" +
           std::to_string(img.height) + " " + to_string(img.format) +
           " (wrong channel count or truncated frame)";
  for (int t : {p.threshold_r, p.threshold_g, p.threshold_b})
    if (t < 1 || t > 255) return "threshold " + std::to_string(t) + " outside 1..255";
  return {};
}

// One pass over the image; false when a cap abandoned it.
bool scan(const Image& img, const DetectorParams& p, Clusterer& c) {
  if (img.format == PixelFormat::bayer_rggb8) return scan_bayer(img, p, c);
  if (img.format == PixelFormat::bgr8) return scan_interleaved(img, 3, 2, 1, 0, p, c);
  if (img.format == PixelFormat::rgb8) return scan_interleaved(img, 3, 0, 1, 2, p, c);
  return scan_interleaved(img, 1, 0, 0, 0, p, c);
}

// Every provisional cluster's sums added into its root's.
void merge_into_roots(Workspace& ws, Clusterer& c) {
  const int n = static_cast<int>(ws.parent.size());
  for (int l = 0; l < n; ++l) {
    const int root = c.find(l);
    if (root == l) continue;
    auto& d = ws.stats[root];
    const auto& s = ws.stats[l];
    d.w += s.w, d.wx += s.wx, d.wy += s.wy, d.intensity += s.intensity;
    d.r += s.r, d.g += s.g, d.b += s.b, d.samples += s.samples, d.lit += s.lit;
    d.peak = std::max(d.peak, s.peak);
    d.active |= s.active;
    d.x0 = std::min(d.x0, s.x0), d.x1 = std::max(d.x1, s.x1);
    d.y0 = std::min(d.y0, s.y0), d.y1 = std::max(d.y1, s.y1);
  }
}

// Whether a merged cluster of `area_px` is an LED spot: area limits, not a hot pixel, not
// elongated, filling enough of its bounding box.
bool is_spot(const Image& img, const DetectorParams& p, const Workspace::Stats& s, int area_px) {
  if (area_px < p.min_area_px || area_px > p.max_area_px || s.w <= 0) return false;
  if (s.lit <= 1 && is_hot_pixel(img, p, s)) return false;
  if (p.max_elongation > 0) {
    const double bw = s.x1 - s.x0 + 1, bh = s.y1 - s.y0 + 1;
    // +1 on both sides so that tiny clusters (1x3) are not judged by their quantised shape.
    if ((std::max(bw, bh) + 1.0) / (std::min(bw, bh) + 1.0) > p.max_elongation) return false;
  }
  return !(p.min_fill > 0 &&
           s.samples < p.min_fill * static_cast<double>(s.x1 - s.x0 + 1) * (s.y1 - s.y0 + 1));
}

// The blob of a spot: centroid (refined in a Gaussian window), size, brightness, hue and class.
Blob blob_of(const Image& img, const DetectorParams& p, const Workspace::Stats& s, int area_px,
             const std::vector<HueInterval>& classes) {
  Blob b;
  b.u_px = s.wx / s.w;
  b.v_px = s.wy / s.w;
  if (p.window_sigma_px > 0) refine_centroid(img, p, s, b);
  b.area_px = area_px;
  b.peak = s.peak;
  b.intensity = s.intensity;
  if (img.format == PixelFormat::mono8) {
    b.hue_deg = 0.0;
    b.colour = kUnknownColour;
  } else {
    b.hue_deg = hue_deg(s.r, s.g, s.b);
    b.colour = saturation(s.r, s.g, s.b) < p.min_saturation ? kUnknownColour
                                                            : classify_hue(b.hue_deg, classes);
  }
  return b;
}

}  // namespace

CameraBlobs detect(const Image& img, const DetectorParams& p,
                   const std::vector<HueInterval>& classes, Workspace& ws) {
  CameraBlobs out;
  auto fail = [&](std::string why) {
    out.ok = false;
    out.status = std::move(why);
    return out;
  };
  if (std::string problem = image_problem(img, p); !problem.empty()) return fail(problem);

  const bool bayer = img.format == PixelFormat::bayer_rggb8;
  const int64_t samples =
      bayer ? int64_t{img.width / 2} * (img.height / 2) : int64_t{img.width} * img.height;
  const int64_t max_bright = std::max<int64_t>(
      1, static_cast<int64_t>(p.max_bright_fraction * static_cast<double>(samples)));
  Clusterer c(ws, p, max_bright);
  const bool done = scan(img, p, c);
  if (!done && c.flooded())
    return fail("more than " + fixed(100.0 * p.max_bright_fraction, 1) +
                " % of the image is above threshold (saturated or flooded frame): no blobs");
  if (!done && c.capped())
    return fail("more than " + std::to_string(p.max_clusters) +
                " clusters in the image (cap max_clusters): noise or specks, no blobs");

  // The roots in scan order are the clusters.
  merge_into_roots(ws, c);
  const int area_scale = bayer ? 4 : 1;
  for (int l = 0; l < static_cast<int>(ws.parent.size()); ++l) {
    if (ws.parent[l] != l) continue;
    const auto& s = ws.stats[l];
    const int area = s.samples * area_scale;
    if (is_spot(img, p, s, area)) out.blobs.push_back(blob_of(img, p, s, area, classes));
  }
  return out;
}

CameraBlobs detect(const Image& image, const DetectorParams& params,
                   const std::vector<HueInterval>& classes) {
  Workspace ws;
  return detect(image, params, classes, ws);
}

}  // namespace mimic::led_blobs
