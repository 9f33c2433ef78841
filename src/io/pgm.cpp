#include "ofnav/io/pgm.hpp"

#include <fmt/format.h>
#include <stb/stb_image.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

#include "file_text.hpp"
#include "ofnav/io/format_error.hpp"
#include "ofnav/map/occupancy_grid.hpp"

namespace ofnav::io {

namespace fs = std::filesystem;

namespace {

// A map image becomes a grid of as many cells, so it may have at most kMaxGridCells pixels; the
// header is checked against that before anything is allocated.
constexpr long long kMaxSide = 1 << 20;
constexpr long long kMaxPixels = static_cast<long long>(kMaxGridCells);

bool isPgmSpace(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

// Netpbm header tokenizer: whitespace separates tokens and '#' starts a comment that runs to
// the end of the line.
class PgmScanner {
 public:
  PgmScanner(const fs::path& file, std::string_view data) : file_(file), data_(data) {}

  std::size_t pos() const { return pos_; }
  void setPos(std::size_t p) { pos_ = p; }
  std::string_view data() const { return data_; }

  void skipSpaceAndComments() {
    while (pos_ < data_.size()) {
      if (isPgmSpace(data_[pos_])) {
        ++pos_;
      } else if (data_[pos_] == '#') {
        while (pos_ < data_.size() && data_[pos_] != '\n' && data_[pos_] != '\r') ++pos_;
      } else {
        break;
      }
    }
  }

  /// The next token, or an empty view at the end of the data.
  std::string_view token() {
    skipSpaceAndComments();
    const std::size_t start = pos_;
    while (pos_ < data_.size() && !isPgmSpace(data_[pos_]) && data_[pos_] != '#') ++pos_;
    return data_.substr(start, pos_ - start);
  }

  /// A decimal header field in [1, max]; `what` names it for the error message.
  long long headerNumber(const char* what, long long max) {
    const std::string location = fmt::format("header field '{}'", what);
    const std::string_view t = token();
    if (t.empty()) throw FormatError(file_, location, "missing: the file ends inside the header");
    const long long v = parseDecimal(t, max);
    if (v < 0) {
      throw FormatError(
          file_, location,
          fmt::format("expected a decimal number, got '{}'", detail::printable(t, 24)));
    }
    if (v == 0) throw FormatError(file_, location, "must be at least 1, got 0");
    if (v > max) {
      throw FormatError(
          file_, location,
          fmt::format("{} exceeds the supported maximum {}", detail::printable(t, 24), max));
    }
    return v;
  }

  /// Parses an all-digits token; returns -1 if it is not one and max + 1 when it exceeds max.
  static long long parseDecimal(std::string_view t, long long max) {
    if (t.empty()) return -1;
    long long v = 0;
    for (char c : t) {
      if (c < '0' || c > '9') return -1;
      if (v <= max) v = v * 10 + (c - '0');
    }
    return v > max ? max + 1 : v;
  }

 private:
  const fs::path& file_;
  std::string_view data_;
  std::size_t pos_ = 0;
};

RasterImage decodePgm(const fs::path& file, std::string_view data) {
  if (data.size() < 2 || data[0] != 'P' || (data[1] != '5' && data[1] != '2')) {
    if (data.size() >= 2 && data[0] == 'P' && data[1] >= '1' && data[1] <= '7') {
      throw FormatError(file, "header",
                        fmt::format("unsupported Netpbm type '{}': only grayscale PGM (P5 binary, "
                                    "P2 ASCII) is supported",
                                    detail::printable(data.substr(0, 2), 24)));
    }
    throw FormatError(file, "header",
                      fmt::format("bad magic '{}': expected 'P5' (binary PGM) or 'P2' (ASCII PGM)",
                                  detail::printable(data.substr(0, 2), 24)));
  }
  const bool binary = data[1] == '5';
  if (data.size() > 2 && !isPgmSpace(data[2]) && data[2] != '#') {
    throw FormatError(file, "header",
                      fmt::format("bad magic '{}': the magic number must be followed by whitespace",
                                  detail::printable(data.substr(0, 8), 24)));
  }

  PgmScanner scan(file, data);
  scan.setPos(2);
  const long long width = scan.headerNumber("width", kMaxSide);
  const long long height = scan.headerNumber("height", kMaxSide);
  const long long maxval = scan.headerNumber("maxval", 65535);
  if (width * height > kMaxPixels) {
    throw FormatError(file, "header",
                      fmt::format("{} x {} pixels exceeds the limit of {} pixels (a map cell each)",
                                  width, height, kMaxPixels));
  }

  RasterImage img;
  img.width = static_cast<int>(width);
  img.height = static_cast<int>(height);
  img.channels = 1;
  img.max_value = static_cast<std::uint32_t>(maxval);
  const auto count = static_cast<std::size_t>(width * height);

  if (binary) {
    // Exactly one whitespace character separates maxval from the raster; anything else would
    // shift every sample, so it is an error rather than something to skip.
    std::size_t p = scan.pos();
    if (p >= data.size()) {
      throw FormatError(file, "pixel data", "truncated: the file ends right after the header");
    }
    if (!isPgmSpace(data[p])) {
      throw FormatError(file, "header field 'maxval'",
                        fmt::format("must be followed by a single whitespace character, got '{}'",
                                    detail::printable(data.substr(p, 1), 24)));
    }
    ++p;
    const std::size_t bytes_per_sample = maxval > 255 ? 2 : 1;
    const std::size_t needed = count * bytes_per_sample;
    const std::size_t available = data.size() - p;
    if (available < needed) {
      throw FormatError(file, "pixel data",
                        fmt::format("truncated: {} x {} pixels at {} byte(s) each need {} bytes, "
                                    "only {} follow the header",
                                    width, height, bytes_per_sample, needed, available));
    }
    // Trailing bytes are allowed: Netpbm files may hold several images, we read the first.
    img.samples.resize(count);
    const auto* raster = reinterpret_cast<const unsigned char*>(data.data() + p);
    for (std::size_t i = 0; i < count; ++i) {
      const std::uint32_t v =
          bytes_per_sample == 2
              ? (static_cast<std::uint32_t>(raster[2 * i]) << 8) | raster[2 * i + 1]  // big-endian
              : raster[i];
      if (v > img.max_value) {
        throw FormatError(file,
                          fmt::format("pixel ({}, {})", i % static_cast<std::size_t>(width),
                                      i / static_cast<std::size_t>(width)),
                          fmt::format("sample {} exceeds maxval {}", v, maxval));
      }
      img.samples[i] = static_cast<std::uint16_t>(v);
    }
    return img;
  }

  // P2: whitespace-separated decimal samples. No reserve(count): a lying header must not make
  // us allocate more than the file can actually hold.
  for (std::size_t i = 0; i < count; ++i) {
    const std::string_view t = scan.token();
    const std::string location = fmt::format("pixel ({}, {})", i % static_cast<std::size_t>(width),
                                             i / static_cast<std::size_t>(width));
    if (t.empty()) {
      throw FormatError(file, "pixel data",
                        fmt::format("truncated: {} x {} pixels need {} samples, found only {}",
                                    width, height, count, i));
    }
    const long long v = PgmScanner::parseDecimal(t, maxval);
    if (v < 0) {
      throw FormatError(
          file, location,
          fmt::format("expected a decimal sample, got '{}'", detail::printable(t, 24)));
    }
    if (v > maxval) {
      throw FormatError(
          file, location,
          fmt::format("sample {} exceeds maxval {}", detail::printable(t, 24), maxval));
    }
    img.samples.push_back(static_cast<std::uint16_t>(v));
  }
  // Unlike a binary raster, ASCII leftovers mean the header's dimensions are wrong.
  const std::string_view extra = scan.token();
  if (!extra.empty()) {
    throw FormatError(file, "pixel data",
                      fmt::format("more samples than {} x {} = {}: found '{}' after the last one",
                                  width, height, count, detail::printable(extra, 24)));
  }
  return img;
}

constexpr std::string_view kPngSignature{"\x89PNG\r\n\x1a\n", 8};

bool hasPngSignature(std::string_view data) {
  return data.substr(0, 8) == kPngSignature;
}

std::uint32_t readBe32(std::string_view s, std::size_t at) {
  return (std::uint32_t(static_cast<unsigned char>(s[at])) << 24) |
         (std::uint32_t(static_cast<unsigned char>(s[at + 1])) << 16) |
         (std::uint32_t(static_cast<unsigned char>(s[at + 2])) << 8) |
         std::uint32_t(static_cast<unsigned char>(s[at + 3]));
}

void appendBe32(std::string& s, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) s += static_cast<char>((v >> shift) & 0xffu);
}

std::uint32_t pngCrc32(std::string_view bytes) {  // ISO 3309 CRC-32, as PNG chunks use
  std::uint32_t crc = 0xffffffffu;
  for (const char c : bytes) {
    crc ^= static_cast<unsigned char>(c);
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xffffffffu;
}

// An indexed PNG whose pixels use an index beyond its palette (PLTE) is invalid (libpng flags
// it: "Read palette index exceeding num_palette"), and stb expands such an index from
// uninitialised palette entries, so the map would silently get arbitrary cells. To catch it,
// the PLTE chunk is padded to 256 entries of one sentinel colour that no real entry has; a
// decoded pixel of that colour used an index beyond the palette.
struct PaletteGuard {
  std::string patched;      ///< the file with its PLTE padded (empty: nothing to guard)
  std::size_t entries = 0;  ///< the palette's own length
  unsigned char sentinel[3] = {0, 0, 0};
};

PaletteGuard guardPalette(const fs::path& file, std::string_view data) {
  PaletteGuard g;
  // Walk the chunks up to the image data; anything malformed is left to stb, which reports it.
  std::size_t at = 8;
  bool indexed = false;
  std::size_t plte_at = 0;
  std::uint32_t plte_len = 0;
  while (at + 12 <= data.size()) {
    const std::uint32_t len = readBe32(data, at);
    if (len > data.size() - at - 12) return g;
    const std::string_view type = data.substr(at + 4, 4);
    if (type == "IHDR") {
      if (len < 13) return g;
      indexed = static_cast<unsigned char>(data[at + 8 + 9]) == 3;
    } else if (type == "PLTE") {
      if (plte_at != 0) {
        // stb would use the last one, and the guard would have padded the first.
        throw FormatError(file, "PNG header", "more than one PLTE chunk");
      }
      plte_at = at;
      plte_len = len;
    } else if (type == "tRNS") {
      // stb refuses a tRNS with more entries than the palette; padding the palette would
      // hide that, so leave such a file to stb.
      if (plte_at != 0 && len > plte_len / 3) return g;
    } else if (type == "IDAT" || type == "IEND") {
      break;
    }
    at += 12 + std::size_t(len);
  }
  if (!indexed || plte_at == 0 || plte_len % 3 != 0 || plte_len == 0 || plte_len >= 256 * 3) {
    return g;  // nothing to guard: not indexed, no PLTE (stb reports it) or a full palette
  }
  const std::string_view body = data.substr(plte_at + 8, plte_len);
  g.entries = plte_len / 3;
  // The first colour of the form (0x5a, 0xa5, b) that no entry has (at most 255 entries).
  for (int b = 0; b < 256; ++b) {
    bool used = false;
    for (std::size_t e = 0; e < g.entries && !used; ++e) {
      used = static_cast<unsigned char>(body[3 * e]) == 0x5a &&
             static_cast<unsigned char>(body[3 * e + 1]) == 0xa5 &&
             static_cast<unsigned char>(body[3 * e + 2]) == b;
    }
    if (!used) {
      g.sentinel[0] = 0x5a;
      g.sentinel[1] = 0xa5;
      g.sentinel[2] = static_cast<unsigned char>(b);
      break;
    }
  }
  std::string padded(body);
  for (std::size_t e = g.entries; e < 256; ++e) {
    padded.append(reinterpret_cast<const char*>(g.sentinel), 3);
  }
  g.patched.assign(data.substr(0, plte_at));
  appendBe32(g.patched, static_cast<std::uint32_t>(padded.size()));
  const std::string typed = "PLTE" + padded;
  g.patched += typed;
  appendBe32(g.patched, pngCrc32(typed));
  g.patched.append(data.substr(plte_at + 12 + plte_len));
  return g;
}

RasterImage decodePng(const fs::path& file, std::string_view data) {
  if (!hasPngSignature(data)) {
    throw FormatError(
        file, "header",
        fmt::format("bad magic '{}': not a PNG file", detail::printable(data.substr(0, 8), 24)));
  }
  const PaletteGuard palette = guardPalette(file, data);
  if (!palette.patched.empty()) data = palette.patched;
  if (data.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw FormatError(file, "", "PNG file too large");
  }
  const auto* buf = reinterpret_cast<const stbi_uc*>(data.data());
  const int len = static_cast<int>(data.size());
  int w = 0;
  int h = 0;
  int comp = 0;
  if (stbi_info_from_memory(buf, len, &w, &h, &comp) == 0) {
    throw FormatError(file, "PNG header",
                      fmt::format("corrupt or unsupported PNG: {}", stbi_failure_reason()));
  }
  if (w <= 0 || h <= 0 || w > kMaxSide || h > kMaxSide ||
      static_cast<long long>(w) * h > kMaxPixels) {
    throw FormatError(
        file, "PNG header",
        fmt::format("{} x {} pixels exceeds the limit of {} pixels (a map cell each)", w, h,
                    kMaxPixels));
  }

  RasterImage img;
  // stb converts 16-bit data to 8 bits unless asked for 16 bits, so ask for what the file has
  // and keep its native channel layout (req_comp 0).
  if (stbi_is_16_bit_from_memory(buf, len) != 0) {
    std::unique_ptr<stbi_us, void (*)(void*)> pixels(
        stbi_load_16_from_memory(buf, len, &w, &h, &comp, 0), stbi_image_free);
    if (!pixels) {
      throw FormatError(file, "pixel data",
                        fmt::format("corrupt or truncated PNG: {}", stbi_failure_reason()));
    }
    img.max_value = 65535;
    img.samples.assign(pixels.get(), pixels.get() + static_cast<std::size_t>(w) * h * comp);
  } else {
    std::unique_ptr<stbi_uc, void (*)(void*)> pixels(
        stbi_load_from_memory(buf, len, &w, &h, &comp, 0), stbi_image_free);
    if (!pixels) {
      throw FormatError(file, "pixel data",
                        fmt::format("corrupt or truncated PNG: {}", stbi_failure_reason()));
    }
    img.max_value = 255;
    img.samples.assign(pixels.get(), pixels.get() + static_cast<std::size_t>(w) * h * comp);
    if (!palette.patched.empty() && comp >= 3) {
      for (std::size_t i = 0; i < img.samples.size(); i += static_cast<std::size_t>(comp)) {
        if (img.samples[i] == palette.sentinel[0] && img.samples[i + 1] == palette.sentinel[1] &&
            img.samples[i + 2] == palette.sentinel[2]) {
          const std::size_t pixel = i / static_cast<std::size_t>(comp);
          throw FormatError(
              file, "pixel data",
              fmt::format("pixel (column {}, row {}) uses a palette index beyond the palette's "
                          "{} entries (PLTE)",
                          pixel % static_cast<std::size_t>(w), pixel / static_cast<std::size_t>(w),
                          palette.entries));
        }
      }
    }
  }
  if (comp < 1 || comp > 4) {
    throw FormatError(file, "PNG header", fmt::format("unsupported channel count {}", comp));
  }
  img.width = w;
  img.height = h;
  img.channels = comp;
  return img;
}

}  // namespace

RasterImage readPgm(const fs::path& file) {
  return decodePgm(file, detail::readWholeFile(file, "image"));
}

RasterImage readPng(const fs::path& file) {
  return decodePng(file, detail::readWholeFile(file, "image"));
}

RasterImage readImage(const fs::path& file) {
  const std::string data = detail::readWholeFile(file, "image");
  if (data.empty()) throw FormatError(file, "header", "the image file is empty");
  if (hasPngSignature(data)) return decodePng(file, data);
  if (data[0] == 'P' && data.size() >= 2 && data[1] >= '1' && data[1] <= '7') {
    return decodePgm(file, data);
  }
  throw FormatError(file, "header",
                    fmt::format("unrecognised image format (file starts with '{}'): expected PGM "
                                "(P5/P2) or PNG",
                                detail::printable(std::string_view(data).substr(0, 8), 24)));
}

std::string encodePgm(int width, int height, const std::vector<std::uint8_t>& gray) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument(
        fmt::format("encodePgm: width and height must be positive, got {} x {}", width, height));
  }
  const std::size_t count = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (gray.size() != count) {
    throw std::invalid_argument(fmt::format("encodePgm: {} x {} image needs {} samples, got {}",
                                            width, height, count, gray.size()));
  }
  std::string out = fmt::format("P5\n{} {}\n255\n", width, height);
  out.append(reinterpret_cast<const char*>(gray.data()), gray.size());
  return out;
}

}  // namespace ofnav::io
