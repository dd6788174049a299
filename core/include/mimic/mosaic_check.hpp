// Whether a single-channel frame looks like a raw Bayer mosaic: a cheap check for frames read as
// mono8, where a colour camera's raw output would be taken for grey and the colour lost.
//
// Every Bayer layout repeats a 2 x 2 cell with its two green filters on one diagonal. In a mosaic
// of coloured light the two greens agree while every pair of side-by-side pixels sits behind two
// different filters, so the cells' side differences far exceed their differences along the
// steadier diagonal. In a grey picture both diagonals are alike and at least as far apart as the
// sides (a smooth falloff: a ratio below 1). Only cells with a bright pixel count (>= the level),
// so that a dark background's noise does not dilute the few lit cells of an LED marker; the dark
// rows are skipped with one max per row, so a frame costs about a pass over its bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mimic/packets/frames.hpp"

namespace mimic {

struct MosaicEvidence {
  double ratio = 0;  // mean side difference / mean difference along the steadier diagonal
  size_t cells = 0;  // bright 2 x 2 cells counted
  bool looks_like_mosaic = false;
};

inline constexpr int kMosaicMinLevel = 24;      // of 255: brighter than dark-frame noise
inline constexpr double kMosaicMinRatio = 1.3;  // mosaics of LED markers: 1.6 and more
inline constexpr size_t kMosaicMinCells = 16;   // fewer bright cells: no verdict (false)

// `pixels`: `height` rows of `width` bytes, `stride_bytes` apart.
MosaicEvidence mosaic_evidence(const uint8_t* pixels, int width, int height, int stride_bytes);

// The warning for a frame that looks like a mosaic but is read as mono8, naming `where` (a file,
// a camera) and what to set instead.
std::string mosaic_read_as_mono_warning(const std::string& where, const MosaicEvidence& e,
                                        const std::string& instead);

// The check as a source runs it: per camera, the frames read as mono8 are looked at until one is
// bright enough to tell (at most kMosaicFramesChecked of them), and a mosaic is reported once.
inline constexpr int kMosaicFramesChecked = 25;
class MosaicWatch {
 public:
  explicit MosaicWatch(size_t cameras = 0) : checked_(cameras, 0) {}
  // The evidence when `image` (camera `camera`) is the frame to warn about, else nullopt; images
  // of other formats than mono8 are not looked at.
  std::optional<MosaicEvidence> check(size_t camera, const Image& image);

 private:
  std::vector<int> checked_;  // frames looked at, per camera; kMosaicFramesChecked: decided
};

}  // namespace mimic
