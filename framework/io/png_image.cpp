#include "framework/io/png_image.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace hpsim {

namespace {

void append_big_endian(std::string& out, std::uint32_t value) {
  for (int shift = 24; shift >= 0; shift -= 8)
    out.push_back(static_cast<char>((value >> shift) & 0xFFu));
}

void append_chunk(std::string& out, const char* type, const std::string& data) {
  append_big_endian(out, static_cast<std::uint32_t>(data.size()));
  const std::string typed = std::string(type) + data;
  out += typed;
  append_big_endian(out, png_crc32(typed));
}

// RFC 1950's checksum of the uncompressed data, which ends the zlib stream.
std::uint32_t adler32(const std::string& bytes) {
  constexpr std::uint32_t kModulus = 65521;
  std::uint32_t low = 1;
  std::uint32_t high = 0;
  for (const char byte : bytes) {
    low = (low + static_cast<std::uint8_t>(byte)) % kModulus;
    high = (high + low) % kModulus;
  }
  return (high << 16) | low;
}

// A zlib stream (RFC 1950) of deflate blocks of type 0, "stored" (RFC 1951 section 3.2.4).
std::string zlib_stored(const std::string& raw) {
  constexpr std::size_t kLargestStoredBlock = 65535;
  std::string out = "\x78\x01";  // deflate, 32 KiB window; header check bits for 0x7801
  std::size_t offset = 0;
  do {
    const std::size_t length = std::min(kLargestStoredBlock, raw.size() - offset);
    const bool last = offset + length == raw.size();
    out.push_back(static_cast<char>(last ? 1 : 0));
    const auto length16 = static_cast<std::uint16_t>(length);
    const auto complement = static_cast<std::uint16_t>(~length16);
    for (const std::uint16_t field : {length16, complement}) {
      out.push_back(static_cast<char>(field & 0xFFu));
      out.push_back(static_cast<char>(field >> 8));
    }
    out.append(raw, offset, length);
    offset += length;
  } while (offset < raw.size());
  append_big_endian(out, adler32(raw));
  return out;
}

}  // namespace

std::uint32_t png_crc32(const std::string& bytes) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> entries{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int bit = 0; bit < 8; ++bit) c = (c & 1u) != 0 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      entries[n] = c;
    }
    return entries;
  }();
  std::uint32_t crc = 0xFFFFFFFFu;
  for (const char byte : bytes)
    crc = table[(crc ^ static_cast<std::uint8_t>(byte)) & 0xFFu] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

RgbImage::RgbImage(int width, int height, RgbColour background) : width_(width), height_(height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("an image needs a positive size");
  pixels_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), background);
}

void RgbImage::fill_rectangle(int x, int y, int width, int height, RgbColour colour) {
  const int right = std::min(width_, x + width);
  const int bottom = std::min(height_, y + height);
  for (int row = std::max(0, y); row < bottom; ++row) {
    for (int column = std::max(0, x); column < right; ++column)
      pixels_[index(column, row)] = colour;
  }
}

std::string RgbImage::png() const {
  std::string header;
  append_big_endian(header, static_cast<std::uint32_t>(width_));
  append_big_endian(header, static_cast<std::uint32_t>(height_));
  // Bit depth 8, colour type 2 (RGB), deflate, adaptive filtering, no interlace.
  header += std::string("\x08\x02\x00\x00\x00", 5);
  std::string scanlines;
  scanlines.reserve(pixels_.size() * 3 + static_cast<std::size_t>(height_));
  for (int row = 0; row < height_; ++row) {
    scanlines.push_back('\0');  // filter type 0: the row as it is
    for (int column = 0; column < width_; ++column) {
      const RgbColour& pixel = pixels_[index(column, row)];
      scanlines.push_back(static_cast<char>(pixel.red));
      scanlines.push_back(static_cast<char>(pixel.green));
      scanlines.push_back(static_cast<char>(pixel.blue));
    }
  }
  std::string file = "\x89PNG\r\n\x1a\n";
  append_chunk(file, "IHDR", header);
  append_chunk(file, "IDAT", zlib_stored(scanlines));
  append_chunk(file, "IEND", "");
  return file;
}

}  // namespace hpsim
