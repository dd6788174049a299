// The size and channel count of a PNG or JPEG file, read from its header without decoding, so
// that a file that cannot match the rig calibration (another size, or a decompression bomb: a
// 20000 x 20000 PNG of one colour is about a megabyte) is refused before any pixel is decoded.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace mimic::image_files {

// Largest image the source decodes when nothing says what size to expect (2^28 pixels, about
// 800 MB as RGB); a camera of the rig never comes near.
inline constexpr uint64_t kMaxDecodedPixels = uint64_t(1) << 28;

struct ImageHeader {
  enum class Kind {
    png,
    jpeg,
    other,    // not PNG or JPEG: the decoder is asked
    damaged,  // PNG or JPEG magic, but the header is cut short or inconsistent; `problem` says how
  };
  Kind kind = Kind::other;
  int64_t width = 0, height = 0;
  int channels = 0;  // as OpenCV's IMREAD_UNCHANGED returns them (PNG palette: 3)
  int bit_depth = 8;
  std::string problem;
};

// Reads at most the first 1 MiB of `file` (JPEG frames start after the metadata segments).
ImageHeader read_image_header(const std::filesystem::path& file);

}  // namespace mimic::image_files
