#include "mimic/image_files/image_header.hpp"

#include <algorithm>
#include <array>
#include <fstream>
#include <vector>

namespace mimic::image_files {

namespace {

constexpr size_t kMaxHeaderScanBytes = 1u << 20;

uint32_t be32(const uint8_t* p) {
  return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | uint32_t(p[3]);
}
uint16_t be16(const uint8_t* p) { return uint16_t(p[0] << 8 | p[1]); }

ImageHeader damaged(ImageHeader::Kind kind, std::string why) {
  ImageHeader h;
  h.kind = ImageHeader::Kind::damaged;
  h.problem = (kind == ImageHeader::Kind::png ? "PNG header: " : "JPEG header: ") + std::move(why);
  return h;
}

// PNG (ISO/IEC 15948): the signature, then the IHDR chunk: width, height, bit depth, colour type.
ImageHeader png_header(const std::vector<uint8_t>& b) {
  using K = ImageHeader::Kind;
  if (b.size() < 8 + 8 + 13) return damaged(K::png, "cut short before the end of IHDR");
  if (be32(&b[8]) != 13 || std::string(b.begin() + 12, b.begin() + 16) != "IHDR")
    return damaged(K::png, "the first chunk is not a 13-byte IHDR");
  ImageHeader h;
  h.kind = K::png;
  h.width = be32(&b[16]);
  h.height = be32(&b[20]);
  h.bit_depth = b[24];
  switch (b[25]) {
    case 0:
      h.channels = 1;
      break;
    case 2:
    case 3:  // a palette decodes to colour
      h.channels = 3;
      break;
    case 4:
      h.channels = 2;
      break;
    case 6:
      h.channels = 4;
      break;
    default:
      return damaged(K::png, "unknown colour type " + std::to_string(b[25]));
  }
  if (h.width == 0 || h.height == 0 || h.width > 0x7fffffff || h.height > 0x7fffffff)
    return damaged(K::png, "image size " + std::to_string(h.width) + "x" +
                               std::to_string(h.height) + " is out of the PNG range");
  return h;
}

bool jpeg_frame_marker(uint8_t m) {
  // SOF0..SOF15 except DHT (C4), JPG (C8) and DAC (CC).
  return m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC;
}

// JPEG (ITU T.81): segments up to the first start-of-frame, which holds height, width and the
// number of components.
ImageHeader jpeg_header(const std::vector<uint8_t>& b) {
  using K = ImageHeader::Kind;
  size_t i = 2;
  while (i + 4 <= b.size()) {
    if (b[i] != 0xFF) return damaged(K::jpeg, "no marker at byte " + std::to_string(i));
    const uint8_t m = b[i + 1];
    if (m == 0xFF) {  // fill byte
      ++i;
      continue;
    }
    if (m == 0x01 || (m >= 0xD0 && m <= 0xD8)) {  // markers without a length
      i += 2;
      continue;
    }
    if (m == 0xD9 || m == 0xDA) return damaged(K::jpeg, "image data before any frame header");
    const uint16_t len = be16(&b[i + 2]);
    if (len < 2) return damaged(K::jpeg, "a segment of length " + std::to_string(len));
    if (jpeg_frame_marker(m)) {
      if (len < 8 || i + 2 + 8 > b.size()) return damaged(K::jpeg, "cut short in the frame header");
      ImageHeader h;
      h.kind = K::jpeg;
      h.bit_depth = b[i + 4];
      h.height = be16(&b[i + 5]);
      h.width = be16(&b[i + 7]);
      const int components = b[i + 9];
      h.channels = components == 1 ? 1 : 3;
      if (h.width == 0 || h.height == 0)
        return damaged(K::jpeg,
                       "image size " + std::to_string(h.width) + "x" + std::to_string(h.height));
      return h;
    }
    i += 2 + size_t(len);
  }
  return damaged(K::jpeg, "no frame header in the first " + std::to_string(b.size()) + " bytes");
}

}  // namespace

ImageHeader read_image_header(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::vector<uint8_t> b(kMaxHeaderScanBytes);
  in.read(reinterpret_cast<char*>(b.data()), std::streamsize(b.size()));
  b.resize(size_t(in.gcount()));
  static constexpr std::array<uint8_t, 8> kPng = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (b.size() >= 8 && std::equal(kPng.begin(), kPng.end(), b.begin())) return png_header(b);
  if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) return jpeg_header(b);
  return {};
}

}  // namespace mimic::image_files
