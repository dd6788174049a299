#include "mimic/mosaic_check.hpp"

#include <algorithm>
#include <cstdlib>

#include "mimic/text_format.hpp"

namespace mimic {

namespace {

uint8_t row_max(const uint8_t* p, int n) {
  uint8_t m = 0;
  for (int i = 0; i < n; ++i) m = std::max(m, p[i]);
  return m;
}

}  // namespace

MosaicEvidence mosaic_evidence(const uint8_t* pixels, int width, int height, int stride_bytes) {
  MosaicEvidence e;
  if (!pixels || width < 2 || height < 2) return e;
  const int even_width = width & ~1;
  int64_t side = 0, main_diagonal = 0, anti_diagonal = 0;
  for (int y = 0; y + 1 < height; y += 2) {
    const uint8_t* r0 = pixels + static_cast<ptrdiff_t>(y) * stride_bytes;
    const uint8_t* r1 = r0 + stride_bytes;
    if (row_max(r0, even_width) < kMosaicMinLevel && row_max(r1, even_width) < kMosaicMinLevel)
      continue;
    for (int x = 0; x < even_width; x += 2) {
      const int a = r0[x], b = r0[x + 1], c = r1[x], d = r1[x + 1];
      if (std::max({a, b, c, d}) < kMosaicMinLevel) continue;
      side += std::abs(a - b) + std::abs(c - d) + std::abs(a - c) + std::abs(b - d);
      main_diagonal += std::abs(a - d);
      anti_diagonal += std::abs(b - c);
      ++e.cells;
    }
  }
  const double mean_side = static_cast<double>(side) / 4.0;
  const double diagonal = static_cast<double>(std::min(main_diagonal, anti_diagonal));
  e.ratio = diagonal > 0 ? mean_side / diagonal : (mean_side > 0 ? 1e9 : 0.0);
  e.looks_like_mosaic = e.cells >= kMosaicMinCells && e.ratio >= kMosaicMinRatio;
  return e;
}

std::string mosaic_read_as_mono_warning(const std::string& where, const MosaicEvidence& e,
                                        const std::string& instead) {
  return where + " looks like a raw Bayer mosaic read as mono8 (side-by-side pixels of its 2x2 " +
         "cells differ " + fixed(e.ratio, 1) + " times as much as along their steadier " +
         "diagonal, as behind colour filters); the marker's colours are lost - " + instead;
}

std::optional<MosaicEvidence> MosaicWatch::check(size_t camera, const Image& image) {
  if (image.format != PixelFormat::mono8) return std::nullopt;
  if (checked_.size() <= camera) checked_.resize(camera + 1, 0);
  int& n = checked_[camera];
  if (n >= kMosaicFramesChecked) return std::nullopt;
  const auto e =
      mosaic_evidence(image.pixels.data(), image.width, image.height, image.stride_bytes);
  n = e.cells >= kMosaicMinCells ? kMosaicFramesChecked : n + 1;
  if (!e.looks_like_mosaic) return std::nullopt;
  return e;
}

}  // namespace mimic
