#include "mimic/mosaic_check.hpp"

#include <algorithm>
#include <cstdlib>

#include "mimic/text_format.hpp"

namespace mimic {

namespace {

struct Sums {
  double near = 0, far = 0;
  size_t n = 0;
  void add(int a, int b, int c) {
    if (std::max({a, b, c}) < kMosaicMinLevel) return;
    near += std::abs(b - a);
    far += std::abs(c - a);
    ++n;
  }
  double ratio() const { return far > 0 ? near / far : (near > 0 ? 1e9 : 0.0); }
};

}  // namespace

MosaicEvidence mosaic_evidence(const uint8_t* pixels, int width, int height, int stride_bytes) {
  MosaicEvidence e;
  if (!pixels || width < 3 || height < 3) return e;
  Sums sx, sy;
  for (int y = 0; y + 2 < height; y += kMosaicRowStep) {
    const uint8_t* r0 = pixels + static_cast<ptrdiff_t>(y) * stride_bytes;
    const uint8_t* r1 = r0 + stride_bytes;
    const uint8_t* r2 = r1 + stride_bytes;
    for (int x = 0; x + 2 < width; ++x) {
      sx.add(r0[x], r0[x + 1], r0[x + 2]);
      sy.add(r0[x], r1[x], r2[x]);
    }
  }
  e.ratio_x = sx.ratio();
  e.ratio_y = sy.ratio();
  e.samples = sx.n + sy.n;
  e.looks_like_mosaic = e.samples >= kMosaicMinSamples && e.ratio_x >= kMosaicMinRatio &&
                        e.ratio_y >= kMosaicMinRatio;
  return e;
}

std::string mosaic_read_as_mono_warning(const std::string& where, const MosaicEvidence& e,
                                        const std::string& instead) {
  char ratios[96];
  std::snprintf(ratios, sizeof ratios, "%.1f along rows, %.1f along columns", e.ratio_x, e.ratio_y);
  return where + " looks like a raw Bayer mosaic read as mono8 (neighbouring pixels differ more " +
         "than pixels two apart: " + ratios + "); the marker's colours are lost - " + instead;
}

}  // namespace mimic
