#include "mimic/image_writer/png_writer.hpp"

#include <mimic/trajectory_io.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace mimic::image_writer {

void write_png(const Image& image, const std::filesystem::path& file) {
  if (image.empty()) throw std::runtime_error("image_writer: empty image for " + file.string());
  const int ch = channels(image.format);
  if (image.stride_bytes < image.width * ch ||
      image.pixels.size() < static_cast<size_t>(image.stride_bytes) * image.height)
    throw std::runtime_error("image_writer: image for " + file.string() +
                             " is smaller than its size says");
  const cv::Mat view(image.height, image.width, ch == 3 ? CV_8UC3 : CV_8UC1,
                     const_cast<uint8_t*>(image.pixels.data()),
                     static_cast<size_t>(image.stride_bytes));
  // A fresh buffer for the conversion: `view` is the packet's (immutable) pixels.
  cv::Mat out;
  if (image.format == PixelFormat::rgb8)
    cv::cvtColor(view, out, cv::COLOR_RGB2BGR);
  else
    out = view;
  std::vector<uint8_t> png;
  bool ok = false;
  try {
    ok = cv::imencode(".png", out, png);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("image_writer: cannot encode " + file.string() + " (" + e.msg + ")");
  }
  if (!ok) throw std::runtime_error("image_writer: cannot encode " + file.string());
  // Through a part file renamed into place: a run stopped mid-write leaves no truncated image
  // that image_files would later read as a frame.
  try {
    write_text_file(file, std::string(png.begin(), png.end()));
  } catch (const std::exception& e) {
    throw std::runtime_error("image_writer: " + std::string(e.what()));
  }
}

}  // namespace mimic::image_writer
