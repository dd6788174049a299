// Whether a single-channel frame looks like a raw Bayer mosaic: a cheap check for frames read as
// mono8, where a colour camera's raw output would be taken for grey and the colour lost.
//
// In a mosaic of a coloured scene, neighbouring pixels sit behind different colour filters while
// pixels two apart share one, so |p(x+1) - p(x)| exceeds |p(x+2) - p(x)| along both axes. In a
// grey picture the nearer pixel is at least as alike: a smooth gradient gives a ratio of 1/2,
// a step edge 1/2, sensor noise 1. Only bright places count (max of the three >= kMinLevel), so
// that a dark background's noise does not dilute the few lit pixels of an LED marker.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace mimic {

struct MosaicEvidence {
  double ratio_x = 0, ratio_y = 0;  // sum |d1| / sum |d2| along rows and along columns
  size_t samples = 0;               // bright places counted (both axes together)
  bool looks_like_mosaic = false;
};

inline constexpr int kMosaicMinLevel = 24;        // of 255: brighter than dark-frame noise
inline constexpr double kMosaicMinRatio = 1.6;    // both axes
inline constexpr size_t kMosaicMinSamples = 200;  // fewer bright places: no verdict (false)
inline constexpr int kMosaicRowStep = 4;          // rows looked at: every 4th (cost ~1/4 frame)

// `pixels`: `height` rows of `width` bytes, `stride_bytes` apart.
MosaicEvidence mosaic_evidence(const uint8_t* pixels, int width, int height, int stride_bytes);

// The warning for a frame that looks like a mosaic but is read as mono8, naming `where` (a file,
// a camera) and what to set instead.
std::string mosaic_read_as_mono_warning(const std::string& where, const MosaicEvidence& e,
                                        const std::string& instead);

}  // namespace mimic
