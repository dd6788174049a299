// Small synthetic test images for the detector tests: Gaussian LED spots at known sub-pixel
// positions, integrated exactly over each pixel's area (erf), so that the true centroid of every
// spot's light is its centre. Rendered once as linear RGB, then quantised to rgb8 or sampled into
// a Bayer RGGB mosaic (each pixel keeps only its own channel), so both formats see the same light.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "mimic/packets/frames.hpp"

namespace mimic::test {

struct Spot {
  double u = 0, v = 0;                   // true centre, pixel centres at integer coordinates
  double sigma_px = 1.2;                 // Gaussian radius
  std::array<double, 3> rgb{200, 0, 0};  // peak value per channel of the (continuous) spot
};

struct LinearImage {
  int width = 0, height = 0;
  std::vector<double> rgb;  // 3 per pixel
};

inline double pixel_integral_1d(double x, double mu, double s) {
  const double k = 1.0 / (std::sqrt(2.0) * s);
  return 0.5 * (std::erf((x + 0.5 - mu) * k) - std::erf((x - 0.5 - mu) * k));
}

// Light of all spots; a spot's peak value is the one a pixel centred on it would get if the
// Gaussian were not integrated (amplitude * 2 pi sigma^2 is its total light per channel).
inline LinearImage render_linear(int w, int h, const std::vector<Spot>& spots,
                                 double background = 4.0) {
  LinearImage img{w, h, std::vector<double>(static_cast<size_t>(w) * h * 3, background)};
  for (const auto& s : spots) {
    const int r = static_cast<int>(std::ceil(5 * s.sigma_px));
    const int x0 = std::max(0, static_cast<int>(s.u) - r),
              x1 = std::min(w - 1, static_cast<int>(s.u) + r + 1);
    const int y0 = std::max(0, static_cast<int>(s.v) - r),
              y1 = std::min(h - 1, static_cast<int>(s.v) + r + 1);
    const double total = 2 * M_PI * s.sigma_px * s.sigma_px;
    for (int y = y0; y <= y1; ++y) {
      const double fy = pixel_integral_1d(y, s.v, s.sigma_px);
      for (int x = x0; x <= x1; ++x) {
        const double f = fy * pixel_integral_1d(x, s.u, s.sigma_px) * total;
        for (int c = 0; c < 3; ++c)
          img.rgb[(static_cast<size_t>(y) * w + x) * 3 + c] += s.rgb[c] * f;
      }
    }
  }
  return img;
}

inline uint8_t quantise(double v, double noise_sigma, std::mt19937& rng) {
  if (noise_sigma > 0) v += std::normal_distribution<double>(0.0, noise_sigma)(rng);
  return static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L));
}

// An image of L's size in `format`, `bytes_per_pixel` wide, rows without padding, all zero.
inline Image sized_like(const LinearImage& L, PixelFormat format, int bytes_per_pixel) {
  Image img;
  img.width = L.width;
  img.height = L.height;
  img.format = format;
  img.stride_bytes = L.width * bytes_per_pixel;
  img.pixels.resize(static_cast<size_t>(img.stride_bytes) * L.height);
  return img;
}

inline Image to_rgb8(const LinearImage& L, double noise_sigma = 0.0, unsigned seed = 1) {
  std::mt19937 rng(seed);
  Image img = sized_like(L, PixelFormat::rgb8, 3);
  for (size_t i = 0; i < L.rgb.size(); ++i) img.pixels[i] = quantise(L.rgb[i], noise_sigma, rng);
  return img;
}

inline Image to_bayer(const LinearImage& L, double noise_sigma = 0.0, unsigned seed = 1) {
  std::mt19937 rng(seed);
  Image img = sized_like(L, PixelFormat::bayer_rggb8, 1);
  for (int y = 0; y < L.height; ++y)
    for (int x = 0; x < L.width; ++x) {
      const int c = (y % 2 == 0) ? (x % 2 == 0 ? 0 : 1) : (x % 2 == 0 ? 1 : 2);  // R G / G B
      img.pixels[static_cast<size_t>(y) * L.width + x] =
          quantise(L.rgb[(static_cast<size_t>(y) * L.width + x) * 3 + c], noise_sigma, rng);
    }
  return img;
}

// Colours of the thesis marker as driven (§4.3.1.1: a secondary colour's two components share the
// intensity of one primary).
inline std::array<double, 3> led_rgb(int colour, double peak) {
  switch (colour) {
    case 0:
      return {peak, 0, 0};  // red
    case 1:
      return {0, peak, 0};  // green
    case 2:
      return {0, 0, peak};  // blue
    case 3:
      return {0.6 * peak, 0.6 * peak, 0};  // yellow
    default:
      return {0.6 * peak, 0, 0.6 * peak};  // purple
  }
}

// Well-separated spots on a grid, random sub-pixel offsets, random colours.
inline std::vector<Spot> spot_grid(int w, int h, int spacing, double sigma, double peak,
                                   unsigned seed, std::vector<int>* colours = nullptr) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> off(-0.5, 0.5);
  std::uniform_int_distribution<int> col(0, 4);
  std::vector<Spot> spots;
  for (int y = spacing; y < h - spacing / 2; y += spacing)
    for (int x = spacing; x < w - spacing / 2; x += spacing) {
      const int c = col(rng);
      spots.push_back({x + off(rng), y + off(rng), sigma, led_rgb(c, peak)});
      if (colours) colours->push_back(c);
    }
  return spots;
}

}  // namespace mimic::test
