// A picture written as a PNG file (ISO/IEC 15948): 8-bit RGB, no filtering, the image data
// in stored (uncompressed) deflate blocks. The pictures hpsim draws pixel by pixel (a
// Jacobian's pattern) are small, so compression would buy little and cost a dependency.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hpsim {

struct RgbColour {
  std::uint8_t red = 0;
  std::uint8_t green = 0;
  std::uint8_t blue = 0;
};

class RgbImage {
 public:
  RgbImage(int width, int height, RgbColour background);
  int width() const { return width_; }
  int height() const { return height_; }
  void fill_rectangle(int x, int y, int width, int height, RgbColour colour);
  RgbColour at(int x, int y) const { return pixels_[index(x, y)]; }
  // The bytes of a PNG file of the image.
  std::string png() const;

 private:
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(x);
  }
  int width_;
  int height_;
  std::vector<RgbColour> pixels_;
};

// The CRC-32 that PNG chunks carry (polynomial 0xEDB88320, ISO 3309).
std::uint32_t png_crc32(const std::string& bytes);

}  // namespace hpsim
