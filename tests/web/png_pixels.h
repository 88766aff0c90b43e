// The pixels of a PNG, enough to tell a painted page from a blank one: 8-bit greyscale, RGB or
// RGBA, not interlaced (what chromium's --screenshot writes). zlib inflates; the scanline
// filters (PNG spec, section 9) are undone here.
#pragma once

#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace rig::web::testing {

struct Pixels {
  unsigned width = 0, height = 0;
  std::vector<double> luma;  // 0..255 per pixel, row by row
};

inline Pixels decode_png(const std::string& png) {
  if (png.size() < 33 || png.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0)
    throw std::runtime_error("not a PNG");
  const auto be32 = [&](std::size_t at) {
    uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(png[at + i]);
    return v;
  };
  Pixels out;
  int channels = 0;
  std::string idat;
  for (std::size_t at = 8; at + 8 <= png.size();) {
    const uint32_t length = be32(at);
    const std::string type = png.substr(at + 4, 4);
    const std::size_t data = at + 8;
    if (data + length > png.size()) throw std::runtime_error("truncated PNG chunk");
    if (type == "IHDR") {
      out.width = be32(data);
      out.height = be32(data + 4);
      const int depth = static_cast<unsigned char>(png[data + 8]);
      const int color = static_cast<unsigned char>(png[data + 9]);
      const int interlace = static_cast<unsigned char>(png[data + 12]);
      channels = color == 0 ? 1 : color == 2 ? 3 : color == 6 ? 4 : 0;
      if (depth != 8 || channels == 0 || interlace != 0)
        throw std::runtime_error("PNG kind not handled (depth " + std::to_string(depth) +
                                 ", color " + std::to_string(color) + ")");
    } else if (type == "IDAT") {
      idat.append(png, data, length);
    } else if (type == "IEND") {
      break;
    }
    at = data + length + 4;  // and the CRC
  }
  const std::size_t stride = static_cast<std::size_t>(out.width) * channels;
  std::vector<unsigned char> raw((stride + 1) * out.height);
  uLongf raw_size = raw.size();
  if (uncompress(raw.data(), &raw_size, reinterpret_cast<const Bytef*>(idat.data()), idat.size()) !=
          Z_OK ||
      raw_size != raw.size())
    throw std::runtime_error("PNG data does not inflate to its size");
  std::vector<unsigned char> previous(stride, 0), row(stride);
  out.luma.reserve(static_cast<std::size_t>(out.width) * out.height);
  for (unsigned y = 0; y < out.height; ++y) {
    const unsigned char* line = raw.data() + y * (stride + 1);
    const int filter = line[0];
    for (std::size_t i = 0; i < stride; ++i) {
      const int a = i >= static_cast<std::size_t>(channels) ? row[i - channels] : 0;
      const int b = previous[i];
      const int c = i >= static_cast<std::size_t>(channels) ? previous[i - channels] : 0;
      int predicted = 0;
      switch (filter) {
        case 0:
          predicted = 0;
          break;
        case 1:
          predicted = a;
          break;
        case 2:
          predicted = b;
          break;
        case 3:
          predicted = (a + b) / 2;
          break;
        case 4: {
          const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
          predicted = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
          break;
        }
        default:
          throw std::runtime_error("PNG filter " + std::to_string(filter));
      }
      row[i] = static_cast<unsigned char>(line[1 + i] + predicted);
    }
    for (unsigned x = 0; x < out.width; ++x) {
      const unsigned char* p = row.data() + static_cast<std::size_t>(x) * channels;
      out.luma.push_back(channels < 3 ? p[0] : 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2]);
    }
    std::swap(previous, row);
  }
  return out;
}

// Variance of the luma over all pixels, and the share of pixels not the page's background
// (the most common value).
struct PixelStats {
  double variance = 0;
  double painted_fraction = 0;
};

inline PixelStats pixel_stats(const Pixels& p) {
  PixelStats s;
  if (p.luma.empty()) return s;
  double sum = 0, sum2 = 0;
  std::vector<std::size_t> histogram(256, 0);
  for (const double v : p.luma) {
    sum += v;
    sum2 += v * v;
    ++histogram[static_cast<std::size_t>(std::lround(v)) & 255];
  }
  const double n = static_cast<double>(p.luma.size());
  s.variance = sum2 / n - (sum / n) * (sum / n);
  std::size_t background = 0;
  for (const std::size_t h : histogram) background = std::max(background, h);
  s.painted_fraction = 1.0 - static_cast<double>(background) / n;
  return s;
}

}  // namespace rig::web::testing
