// Writing a mimic::Image as an 8-bit PNG: colour formats as a colour PNG (RGB order in the
// file), Bayer and mono as a single-channel PNG holding the raw values.
#pragma once

#include <filesystem>

#include "mimic/packets/frames.hpp"

namespace mimic::image_writer {

// Throws std::runtime_error naming the file when the image is empty or cannot be written.
void write_png(const Image& image, const std::filesystem::path& file);

}  // namespace mimic::image_writer
