#include "tag_amcl/map/map_image.h"

#include <png.h>

#include <algorithm>
#include <cctype>
#include <csetjmp>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>

namespace tag_amcl {
namespace {

// cv::cvtColor's 8-bit BGR -> gray: Y = (9798 R + 19235 G + 3735 B + 2^14) >> 15.
uint8_t Gray(int r, int g, int b) { return static_cast<uint8_t>((9798 * r + 19235 * g + 3735 * b + 16384) >> 15); }

[[noreturn]] void Fail(const std::string& why) { throw std::runtime_error(why); }

// --- PNM ---------------------------------------------------------------------

class PnmReader {
 public:
  explicit PnmReader(std::string bytes) : bytes_(std::move(bytes)) {}

  MapImage read() {
    const char kind = bytes_[1];
    const bool bitmap = kind == '1' || kind == '4', colour = kind == '3' || kind == '6';
    const bool ascii = kind >= '1' && kind <= '3';
    pos_ = 2;
    MapImage image;
    image.width = number("width");
    image.height = number("height");
    if (image.width <= 0 || image.height <= 0) Fail("has no pixels");
    const int maxval = bitmap ? 1 : number("maxval");
    if (maxval <= 0) Fail("has maxval " + std::to_string(maxval));
    if (maxval > 255) Fail("must have 8-bit pixels (maxval " + std::to_string(maxval) + ")");
    // As OpenCV: text values clamped to maxval and scaled to 0..255 (integer
    // division), a bitmap's 1 black; binary bytes taken as they are.
    uint8_t lut[256];
    for (int i = 0; i < 256; ++i) {
      lut[i] = static_cast<uint8_t>(ascii || bitmap ? (std::min(i, maxval) * 255 / maxval) ^ (bitmap ? 255 : 0) : i);
    }
    if (!ascii) ++pos_;  // the one whitespace character before the raster
    const size_t n = static_cast<size_t>(image.width) * image.height;
    image.gray.resize(n);
    const int channels = colour ? 3 : 1;
    const size_t row_bytes = kind == '4' ? (image.width + 7) / 8 : static_cast<size_t>(image.width) * channels;
    if (!ascii && bytes_.size() - std::min(pos_, bytes_.size()) < row_bytes * image.height) Fail("is truncated");
    for (int y = 0; y < image.height; ++y) {
      const size_t row = pos_ + y * row_bytes;
      for (int x = 0; x < image.width; ++x) {
        int v[3];
        for (int c = 0; c < channels; ++c) {
          if (ascii) {
            v[c] = bitmap ? bit() : number("pixel");
          } else if (kind == '4') {
            v[c] = (static_cast<uint8_t>(bytes_[row + x / 8]) >> (7 - x % 8)) & 1;
          } else {
            v[c] = static_cast<uint8_t>(bytes_[row + static_cast<size_t>(x) * channels + c]);
          }
          v[c] = lut[std::min(v[c], 255)];
        }
        image.gray[static_cast<size_t>(y) * image.width + x] =
            colour ? Gray(v[0], v[1], v[2]) : static_cast<uint8_t>(v[0]);
      }
    }
    return image;
  }

 private:
  void skipSpaceAndComments() {
    while (pos_ < bytes_.size()) {
      if (bytes_[pos_] == '#') {
        while (pos_ < bytes_.size() && bytes_[pos_] != '\n') ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(bytes_[pos_]))) {
        ++pos_;
      } else {
        return;
      }
    }
  }
  int number(const char* what) {
    skipSpaceAndComments();
    if (pos_ >= bytes_.size() || !std::isdigit(static_cast<unsigned char>(bytes_[pos_]))) {
      Fail(std::string(pos_ >= bytes_.size() ? "is truncated (" : "has no number for its ") + what +
           (pos_ >= bytes_.size() ? ")" : ""));
    }
    long value = 0;
    while (pos_ < bytes_.size() && std::isdigit(static_cast<unsigned char>(bytes_[pos_]))) {
      value = value * 10 + (bytes_[pos_++] - '0');
      if (value > (1L << 30)) Fail(std::string("has a ") + what + " too large");
    }
    return static_cast<int>(value);
  }
  int bit() {  // P1: digits need no separator
    skipSpaceAndComments();
    if (pos_ >= bytes_.size()) Fail("is truncated (pixel)");
    const char c = bytes_[pos_++];
    if (c != '0' && c != '1') Fail("has a pixel that is not 0 or 1");
    return c - '0';
  }

  std::string bytes_;
  size_t pos_ = 0;
};

// --- PNG ---------------------------------------------------------------------

struct PngError {
  jmp_buf jump;
  std::string message;
};

void OnPngError(png_structp png, png_const_charp message) {
  auto* error = static_cast<PngError*>(png_get_error_ptr(png));
  error->message = message;
  longjmp(error->jump, 1);
}

void OnPngWarning(png_structp, png_const_charp) {}

// Decoding state on the heap: locals changed between setjmp and longjmp
// would be indeterminate after the jump.
struct PngDecoding {
  PngError error;
  png_structp png = nullptr;
  png_infop info = nullptr;
  std::vector<uint8_t> pixels;
  std::vector<png_bytep> rows;
  int width = 0, height = 0, channels = 0;
  ~PngDecoding() { png_destroy_read_struct(&png, &info, nullptr); }
};

MapImage ReadPng(FILE* file) {
  const auto d = std::make_unique<PngDecoding>();
  d->png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &d->error, OnPngError, OnPngWarning);
  if (d->png == nullptr) Fail("cannot be decoded (libpng)");
  d->info = png_create_info_struct(d->png);
  if (d->info == nullptr) Fail("cannot be decoded (libpng)");
  if (setjmp(d->error.jump)) Fail("cannot be decoded: " + d->error.message);
  png_init_io(d->png, file);
  png_read_info(d->png, d->info);
  if (png_get_bit_depth(d->png, d->info) > 8) Fail("must have 8-bit pixels (16-bit PNG)");
  png_set_expand(d->png);  // palette -> RGB, gray below 8 bits -> 8, tRNS -> alpha
  png_set_interlace_handling(d->png);
  png_read_update_info(d->png, d->info);
  d->width = static_cast<int>(png_get_image_width(d->png, d->info));
  d->height = static_cast<int>(png_get_image_height(d->png, d->info));
  d->channels = png_get_channels(d->png, d->info);
  const size_t row_bytes = png_get_rowbytes(d->png, d->info);
  d->pixels.resize(row_bytes * d->height);
  d->rows.resize(d->height);
  for (int y = 0; y < d->height; ++y) d->rows[y] = d->pixels.data() + y * row_bytes;
  png_read_image(d->png, d->rows.data());

  MapImage image;
  image.width = d->width;
  image.height = d->height;
  const int channels = d->channels;
  image.gray.resize(static_cast<size_t>(image.width) * image.height);
  if (channels == 2 || channels == 4) image.alpha.resize(image.gray.size());
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const uint8_t* p = d->rows[y] + static_cast<size_t>(x) * channels;
      const size_t i = static_cast<size_t>(y) * image.width + x;
      image.gray[i] = channels >= 3 ? Gray(p[0], p[1], p[2]) : p[0];
      if (channels == 2) image.alpha[i] = p[1];
      if (channels == 4) image.alpha[i] = p[3];
    }
  }
  return image;
}

}  // namespace

MapImage ReadMapImage(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail("cannot be read");
  char magic[8] = {};
  in.read(magic, sizeof(magic));
  const std::streamsize got = in.gcount();
  if (got >= 2 && magic[0] == 'P' && magic[1] >= '1' && magic[1] <= '6') {
    in.seekg(0);
    return PnmReader(std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>())).read();
  }
  if (got == 8 && png_sig_cmp(reinterpret_cast<png_const_bytep>(magic), 0, 8) == 0) {
    in.close();
    std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
    if (!file) Fail("cannot be read");
    return ReadPng(file.get());
  }
  Fail("is not a readable image (neither PGM/PPM/PBM nor PNG: convert other formats to PGM)");
}

}  // namespace tag_amcl
