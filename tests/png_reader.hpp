// Reads a PNG file that framework/io/png_image writes, by the format's own rules (chunk
// CRCs, the zlib stream's stored blocks and Adler-32), so tests can check its pixels.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

namespace hpsim::testing {

inline std::uint32_t big_endian(const std::string& bytes, std::size_t at) {
  std::uint32_t value = 0;
  for (std::size_t i = 0; i < 4; ++i)
    value = (value << 8) | static_cast<std::uint8_t>(bytes[at + i]);
  return value;
}

// The CRC bit by bit, as the PNG specification's annex defines it, independent of the
// writer's table.
inline std::uint32_t reference_crc(const std::string& bytes) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (const char byte : bytes) {
    crc ^= static_cast<std::uint8_t>(byte);
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

struct DecodedPng {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::string scanlines;
};

inline DecodedPng decode_png(const std::string& file) {
  DecodedPng image;
  EXPECT_EQ(file.substr(0, 8), std::string("\x89PNG\r\n\x1a\n"));
  std::string zlib;
  std::string types;
  for (std::size_t at = 8; at < file.size();) {
    const std::uint32_t length = big_endian(file, at);
    const std::string typed = file.substr(at + 4, 4 + length);
    EXPECT_EQ(big_endian(file, at + 8 + length), reference_crc(typed)) << typed.substr(0, 4);
    types += typed.substr(0, 4) + " ";
    if (typed.starts_with("IHDR")) {
      image.width = big_endian(typed, 4);
      image.height = big_endian(typed, 8);
      EXPECT_EQ(typed.substr(12), std::string("\x08\x02\x00\x00\x00", 5));
    }
    if (typed.starts_with("IDAT")) zlib += typed.substr(4);
    at += 12 + length;
  }
  EXPECT_EQ(types, "IHDR IDAT IEND ");
  EXPECT_EQ((static_cast<std::uint8_t>(zlib[0]) * 256 + static_cast<std::uint8_t>(zlib[1])) % 31,
            0);
  std::size_t at = 2;
  bool last = false;
  while (!last) {
    last = (zlib[at] & 1) != 0;
    EXPECT_EQ(zlib[at] & 6, 0) << "a stored block";
    const unsigned length = static_cast<std::uint8_t>(zlib[at + 1]) |
                            static_cast<unsigned>(static_cast<std::uint8_t>(zlib[at + 2])) << 8;
    const unsigned complement = static_cast<std::uint8_t>(zlib[at + 3]) |
                                static_cast<unsigned>(static_cast<std::uint8_t>(zlib[at + 4])) << 8;
    EXPECT_EQ(length ^ complement, 0xFFFFu);
    image.scanlines += zlib.substr(at + 5, length);
    at += 5 + length;
  }
  std::uint32_t low = 1, high = 0;
  for (const char byte : image.scanlines) {
    low = (low + static_cast<std::uint8_t>(byte)) % 65521;
    high = (high + low) % 65521;
  }
  EXPECT_EQ(big_endian(zlib, at), (high << 16) | low);
  EXPECT_EQ(at + 4, zlib.size());
  return image;
}

// The colour of pixel (x, y) of a decoded RGB image.
inline std::uint32_t png_pixel(const DecodedPng& image, std::uint32_t x, std::uint32_t y) {
  const std::size_t at = y * (1 + 3 * image.width) + 1 + 3 * x;
  return static_cast<std::uint32_t>(static_cast<std::uint8_t>(image.scanlines[at])) << 16 |
         static_cast<std::uint32_t>(static_cast<std::uint8_t>(image.scanlines[at + 1])) << 8 |
         static_cast<std::uint8_t>(image.scanlines[at + 2]);
}

}  // namespace hpsim::testing
