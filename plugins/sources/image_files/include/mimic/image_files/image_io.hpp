// Reading per-camera image sequences: a glob of our own (std::filesystem + fnmatch(3)), PNG
// decoding into mimic::Image (the file's channel count says what it holds), and a timestamps CSV.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mimic/packets/frames.hpp"

namespace mimic::image_files {

// Files matching a shell pattern (`*`, `?`, `[...]` in any path component; no `**`), sorted by
// name. A pattern without wildcards names one file (returned when it exists). Hidden files match
// only a pattern component that starts with '.'.
std::vector<std::filesystem::path> glob(const std::string& pattern);

struct LoadedImage {
  bool ok = false;
  std::string status;  // why not, naming the file
  // The file holds something else than the parameters say (a colour file where a mosaic was
  // asked for, or the other way round): a configuration error, not a bad frame.
  bool contradiction = false;
  // Another size than expected, or too large to decode (found from the header when it can be).
  bool wrong_size = false;
  Image image;
};

// The colour filter layout of a single-channel raw file, named by its top-left 2 x 2 cell.
enum class BayerPattern { rggb, bggr, grbg, gbrg };
BayerPattern parse_bayer_pattern(const std::string& name);  // rggb, bggr, grbg, gbrg

// What to decode a file as. `format` empty: the file says (3 or 4 channels: rgb8; 1 channel: raw
// Bayer in `pattern`). RGGB mosaics are passed on raw (bayer_rggb8, the detector's fast path);
// the other three patterns are demosaiced to rgb8 (OpenCV, bilinear), since no stage reads them
// raw.
struct ReadFormat {
  std::optional<PixelFormat> format;
  BayerPattern pattern = BayerPattern::rggb;
};

// What a file of `file_channels` channels is decoded as: the requested format, else (auto) RGGB
// mosaics stay raw (bayer_rggb8), other patterns and colour files become rgb8.
PixelFormat decoded_format(const ReadFormat& request, int file_channels);

// Decodes an 8-bit image file: rgb8 / bgr8 need a colour file, bayer_rggb8 / mono8 a
// single-channel file (else `contradiction`). `expect_width/height` > 0 check the size; for PNG
// and JPEG the size is read from the header first, and a file of another size, or of more than
// kMaxDecodedPixels (image_header.hpp), is refused without decoding. Never throws for a bad
// file: the status says what is wrong.
LoadedImage load_image(const std::filesystem::path& file, const ReadFormat& format,
                       int expect_width = 0, int expect_height = 0);
LoadedImage load_image(const std::filesystem::path& file, PixelFormat format, int expect_width = 0,
                       int expect_height = 0);

// A timestamps CSV: an optional header line, then `frame,t_s` rows (seconds). Returns the times in
// row order; throws std::runtime_error naming the file and line.
std::vector<double> read_timestamps(const std::filesystem::path& file);

PixelFormat parse_pixel_format(const std::string& name);  // rgb8, bgr8, bayer_rggb8, mono8

}  // namespace mimic::image_files
