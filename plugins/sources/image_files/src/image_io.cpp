// Image sequence reading. See image_io.hpp.
#include "mimic/image_files/image_io.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "mimic/image_files/image_header.hpp"

namespace fs = std::filesystem;

namespace mimic::image_files {

namespace {

bool has_wildcard(const std::string& s) { return s.find_first_of("*?[") != std::string::npos; }

// Expands the components [i, end) below `base`.
void expand(const fs::path& base, const std::vector<std::string>& parts, size_t i,
            std::vector<fs::path>& out) {
  if (i == parts.size()) {
    std::error_code ec;
    if (fs::is_regular_file(base, ec)) out.push_back(base);
    return;
  }
  const std::string& part = parts[i];
  if (!has_wildcard(part)) {
    const fs::path next = base / part;
    std::error_code ec;
    if (i + 1 == parts.size() || fs::is_directory(next, ec)) expand(next, parts, i + 1, out);
    return;
  }
  std::error_code ec;
  fs::directory_iterator it(base.empty() ? fs::path(".") : base, ec), end;
  if (ec) return;
  std::vector<fs::path> matches;
  for (; it != end; it.increment(ec)) {
    if (ec) break;
    const std::string name = it->path().filename().string();
    // FNM_PERIOD: a leading '.' must be matched explicitly, as in the shell.
    if (fnmatch(part.c_str(), name.c_str(), FNM_PERIOD) == 0)
      matches.push_back(base.empty() ? fs::path(name) : base / name);
  }
  std::sort(matches.begin(), matches.end());
  for (const auto& m : matches) expand(m, parts, i + 1, out);
}

}  // namespace

std::vector<fs::path> glob(const std::string& pattern) {
  std::vector<fs::path> out;
  if (pattern.empty()) return out;
  const fs::path p(pattern);
  std::vector<std::string> parts;
  fs::path base;
  if (p.has_root_path()) base = p.root_path();
  for (const auto& c : p.relative_path()) parts.push_back(c.string());
  // Leading components without wildcards form the base directory.
  size_t i = 0;
  while (i + 1 < parts.size() && !has_wildcard(parts[i])) base /= parts[i++];
  expand(base, parts, i, out);
  std::sort(out.begin(), out.end());
  return out;
}

PixelFormat parse_pixel_format(const std::string& name) {
  if (name == "rgb8") return PixelFormat::rgb8;
  if (name == "bgr8") return PixelFormat::bgr8;
  if (name == "bayer_rggb8") return PixelFormat::bayer_rggb8;
  if (name == "mono8") return PixelFormat::mono8;
  throw std::runtime_error("unknown pixel format '" + name + "' (rgb8, bgr8, bayer_rggb8, mono8)");
}

BayerPattern parse_bayer_pattern(const std::string& name) {
  if (name == "rggb") return BayerPattern::rggb;
  if (name == "bggr") return BayerPattern::bggr;
  if (name == "grbg") return BayerPattern::grbg;
  if (name == "gbrg") return BayerPattern::gbrg;
  throw std::runtime_error("unknown Bayer pattern '" + name + "' (rggb, bggr, grbg, gbrg)");
}

namespace {

// OpenCV names a mosaic after the second row's second and third pixels: an RGGB sensor is
// COLOR_BayerBG (checked against a synthetic mosaic in the tests).
int demosaic_code(BayerPattern p) {
  switch (p) {
    case BayerPattern::rggb:
      return cv::COLOR_BayerBG2RGB;
    case BayerPattern::bggr:
      return cv::COLOR_BayerRG2RGB;
    case BayerPattern::grbg:
      return cv::COLOR_BayerGB2RGB;
    case BayerPattern::gbrg:
      return cv::COLOR_BayerGR2RGB;
  }
  return cv::COLOR_BayerBG2RGB;
}

// What the header alone decides (PNG and JPEG): a damaged header, more than 8 bits, another size
// than expected, or more pixels than kMaxDecodedPixels are refused without decoding a pixel.
bool header_allows_decoding(const ImageHeader& h, const std::string& name, int expect_width,
                            int expect_height, LoadedImage& r) {
  using K = ImageHeader::Kind;
  if (h.kind == K::damaged) {
    r.status = "file " + name + " is unreadable (" + h.problem + ")";
    return false;
  }
  if (h.kind == K::other) return true;
  const std::string size = std::to_string(h.width) + "x" + std::to_string(h.height);
  const std::string unread = " (read from its header; not decoded)";
  if (h.bit_depth > 8) {
    r.status = "file " + name + " is not 8-bit per channel (" + std::to_string(h.bit_depth) +
               " bits)" + unread;
    return false;
  }
  if (expect_width > 0 && expect_height > 0 &&
      (h.width != expect_width || h.height != expect_height)) {
    r.status = "file " + name + " is " + size + ", expected " + std::to_string(expect_width) + "x" +
               std::to_string(expect_height) + unread;
    r.wrong_size = true;
    return false;
  }
  if (uint64_t(h.width) * uint64_t(h.height) > kMaxDecodedPixels) {
    r.status = "file " + name + " is " + size + ", more than the " +
               std::to_string(kMaxDecodedPixels) + " pixels an image may have" + unread;
    r.wrong_size = true;
    return false;
  }
  return true;
}

}  // namespace

LoadedImage load_image(const fs::path& file, PixelFormat format, int expect_width,
                       int expect_height) {
  return load_image(file, ReadFormat{format, BayerPattern::rggb}, expect_width, expect_height);
}

namespace {

// The file decoded as it is (8 bits per channel, of the expected size), or empty with r.status.
cv::Mat decode(const fs::path& file, int expect_width, int expect_height, LoadedImage& r) {
  const std::string name = file.string();
  std::error_code ec;
  if (!fs::exists(file, ec)) {
    r.status = "file " + name + " does not exist";
    return {};
  }
  if (!header_allows_decoding(read_image_header(file), name, expect_width, expect_height, r))
    return {};
  cv::Mat m;
  try {
    m = cv::imread(name, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    r.status = "file " + name + " is unreadable (" + e.msg + ")";
    return {};
  }
  if (m.empty()) {
    r.status = "file " + name + " is unreadable or not an image";
    return {};
  }
  if (m.depth() != CV_8U) {
    r.status = "file " + name + " is not 8-bit per channel";
    return {};
  }
  if (expect_width > 0 && expect_height > 0 &&
      (m.cols != expect_width || m.rows != expect_height)) {
    r.status = "file " + name + " is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) +
               ", expected " + std::to_string(expect_width) + "x" + std::to_string(expect_height);
    r.wrong_size = true;
    return {};
  }
  const int ch = m.channels();
  if (ch != 1 && ch != 3 && ch != 4) {
    r.status = "file " + name + " has " + std::to_string(ch) + " channels (1, 3 or 4 are read)";
    return {};
  }
  return m;
}

// `m` (1, 3 or 4 channels, OpenCV's BGR order) as `format`, or empty with r.status and
// r.contradiction when the file holds another kind of image than asked for.
cv::Mat convert(const cv::Mat& m, const ReadFormat& request, PixelFormat format,
                const std::string& name, LoadedImage& r) {
  const int ch = m.channels();
  const bool colour = format == PixelFormat::rgb8 || format == PixelFormat::bgr8;
  cv::Mat out;
  if (!request.format && ch == 1 && colour) {
    cv::cvtColor(m, out, demosaic_code(request.pattern));
    return out;
  }
  if (colour && ch == 1) {
    r.status = "file " + name +
               " has 1 channel (a raw mosaic or grey), expected a colour image for " +
               to_string(format);
    r.contradiction = true;
    return {};
  }
  if (!colour && ch != 1) {
    r.status = "file " + name + " has " + std::to_string(ch) + " channels, expected 1 for " +
               to_string(format);
    r.contradiction = true;
    return {};
  }
  if (!colour) return m;
  if (ch == 4)
    cv::cvtColor(m, out, cv::COLOR_BGRA2BGR);
  else
    out = m;
  if (format == PixelFormat::rgb8) cv::cvtColor(out, out, cv::COLOR_BGR2RGB);
  return out;
}

// Rows copied out of OpenCV's (possibly padded) layout into a packed mimic::Image.
Image packed_image(const cv::Mat& m, PixelFormat format) {
  Image img;
  img.width = m.cols;
  img.height = m.rows;
  img.format = format;
  img.stride_bytes = m.cols * channels(format);
  img.pixels.resize(static_cast<size_t>(img.stride_bytes) * m.rows);
  for (int y = 0; y < m.rows; ++y) std::copy_n(m.ptr<uint8_t>(y), img.stride_bytes, img.row(y));
  return img;
}

}  // namespace

PixelFormat decoded_format(const ReadFormat& request, int file_channels) {
  if (request.format) return *request.format;
  if (file_channels == 1)
    return request.pattern == BayerPattern::rggb ? PixelFormat::bayer_rggb8 : PixelFormat::rgb8;
  return PixelFormat::rgb8;
}

LoadedImage load_image(const fs::path& file, const ReadFormat& request, int expect_width,
                       int expect_height) {
  LoadedImage r;
  const cv::Mat m = decode(file, expect_width, expect_height, r);
  if (m.empty()) return r;
  const PixelFormat format = decoded_format(request, m.channels());
  const cv::Mat out = convert(m, request, format, file.string(), r);
  if (out.empty()) return r;
  r.image = packed_image(out, format);
  r.ok = true;
  return r;
}

std::vector<double> read_timestamps(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("timestamps " + file.string() + ": cannot be opened");
  std::vector<double> t;
  std::string line;
  size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::stringstream ss(line);
    std::string a, b;
    std::getline(ss, a, ',');
    std::getline(ss, b, ',');
    char* end = nullptr;
    const double v = std::strtod(b.c_str(), &end);
    const bool number =
        !b.empty() && end && (*end == '\0' || std::isspace(static_cast<unsigned char>(*end)));
    if (!number || !std::isfinite(v)) {
      if (n == 1 && t.empty()) continue;  // a header line
      throw std::runtime_error("timestamps " + file.string() + ":" + std::to_string(n) +
                               ": expected frame,t_s with a finite time, found '" + line + "'");
    }
    if (!t.empty() && !(v > t.back()))
      throw std::runtime_error("timestamps " + file.string() + ":" + std::to_string(n) + ": time " +
                               b + " does not increase");
    t.push_back(v);
  }
  if (t.empty()) throw std::runtime_error("timestamps " + file.string() + ": no rows");
  return t;
}

}  // namespace mimic::image_files
