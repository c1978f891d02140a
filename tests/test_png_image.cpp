// The PNG writer: a file that a PNG reader accepts, read back by tests/png_reader.hpp.

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "framework/io/png_image.hpp"
#include "tests/png_reader.hpp"

namespace hpsim {
namespace {

using testing::decode_png;
using testing::DecodedPng;

TEST(PngImage, ReadsBackAsItsPixelsWithValidChecksums) {
  RgbImage image(5, 3, {255, 255, 255});
  image.fill_rectangle(1, 1, 2, 5, {10, 20, 30});  // clipped at the bottom edge
  const DecodedPng decoded = decode_png(image.png());
  ASSERT_EQ(decoded.width, 5u);
  ASSERT_EQ(decoded.height, 3u);
  ASSERT_EQ(decoded.scanlines.size(), 3u * (1 + 5 * 3));
  for (int row = 0; row < 3; ++row) {
    const std::string line = decoded.scanlines.substr(row * 16, 16);
    EXPECT_EQ(line[0], '\0') << "filter type 0";
    for (int column = 0; column < 5; ++column) {
      const bool inside = row >= 1 && column >= 1 && column <= 2;
      EXPECT_EQ(static_cast<std::uint8_t>(line[1 + 3 * column]), inside ? 10 : 255);
      EXPECT_EQ(static_cast<std::uint8_t>(line[3 + 3 * column]), inside ? 30 : 255);
    }
  }
}

TEST(PngImage, ALargeImageSpansSeveralStoredBlocks) {
  // 300 x 100 RGB is 90,100 bytes of scanlines: two stored blocks of at most 65,535.
  RgbImage image(300, 100, {0, 0, 0});
  image.fill_rectangle(299, 99, 1, 1, {1, 2, 3});
  const DecodedPng decoded = decode_png(image.png());
  ASSERT_EQ(decoded.scanlines.size(), 100u * (1 + 300 * 3));
  EXPECT_EQ(decoded.scanlines.substr(decoded.scanlines.size() - 3), std::string("\x01\x02\x03"));
  EXPECT_EQ(png_crc32("123456789"), 0xCBF43926u);  // the check value of CRC-32
}

}  // namespace
}  // namespace hpsim
