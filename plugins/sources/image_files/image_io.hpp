// Reading per-camera image sequences (issue 3 point 4): a glob of our own (std::filesystem +
// fnmatch(3)), PNG decoding into mimic::Image, and a timestamps CSV.
#pragma once

#include <filesystem>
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
  Image image;
};

// Decodes an 8-bit image file as `format`: rgb8 / bgr8 need a colour file (grey is refused),
// bayer_rggb8 / mono8 a single-channel file. `expect_width/height` > 0 check the size. Never
// throws for a bad file: the status says what is wrong.
LoadedImage load_image(const std::filesystem::path& file, PixelFormat format, int expect_width = 0,
                       int expect_height = 0);

// A timestamps CSV: an optional header line, then `frame,t_s` rows (seconds). Returns the times in
// row order; throws std::runtime_error naming the file and line.
std::vector<double> read_timestamps(const std::filesystem::path& file);

PixelFormat parse_pixel_format(const std::string& name);  // rgb8, bgr8, bayer_rggb8, mono8

}  // namespace mimic::image_files
