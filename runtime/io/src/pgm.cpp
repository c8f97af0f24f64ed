/// @file pgm.cpp
/// PGM (P5 binary 8/16-bit, P2 ASCII) reader with header comments.
#include "g2t/io/pgm.hpp"

#include <cctype>
#include <filesystem>
#include <limits>

#include "g2t/common/files.hpp"
#include "g2t/io/errors.hpp"

namespace g2t::io {

namespace {

/// Cursor over the whole file's bytes; header tokens skip whitespace and '#' comments.
class Reader {
 public:
  Reader(std::string path, std::string data) : path_(std::move(path)), data_(std::move(data)) {}

  [[noreturn]] void fail(const std::string& problem) const { throw InputError(path_ + ": " + problem); }

  void skipSpaceAndComments() {
    while (pos_ < data_.size()) {
      const char c = data_[pos_];
      if (c == '#') {
        while (pos_ < data_.size() && data_[pos_] != '\n' && data_[pos_] != '\r') ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else {
        return;
      }
    }
  }

  /// A non-negative decimal number, at most `max`; `what` names it in messages.
  long readNumber(const char* what, long max) {
    skipSpaceAndComments();
    if (pos_ >= data_.size()) fail(std::string("truncated: the file ends before the ") + what);
    if (!std::isdigit(static_cast<unsigned char>(data_[pos_]))) {
      fail(std::string("expected a non-negative integer for the ") + what + " at byte " + std::to_string(pos_));
    }
    long v = 0;
    while (pos_ < data_.size() && std::isdigit(static_cast<unsigned char>(data_[pos_]))) {
      v = v * 10 + (data_[pos_] - '0');
      if (v > max) fail(std::string(what) + " is larger than " + std::to_string(max));
      ++pos_;
    }
    if (pos_ < data_.size() && !std::isspace(static_cast<unsigned char>(data_[pos_])) && data_[pos_] != '#') {
      fail(std::string("unexpected character after the ") + what + " at byte " + std::to_string(pos_));
    }
    return v;
  }

  std::size_t pos() const { return pos_; }
  void advance(std::size_t n) { pos_ += n; }
  std::size_t remaining() const { return data_.size() - pos_; }
  unsigned char byte(std::size_t at) const { return static_cast<unsigned char>(data_[at]); }
  const std::string& data() const { return data_; }

 private:
  std::string path_;
  std::string data_;
  std::size_t pos_ = 0;
};

}  // namespace

PgmImage readPgm(const std::string& path, std::int64_t max_pixels) {
  // ASCII needs at most ~6 bytes a sample plus comments; binary 2. Larger files are refused unread.
  const std::size_t max_bytes = static_cast<std::size_t>(max_pixels) * 8 + (1u << 20);
  std::string bytes;
  try {
    bytes = common::readFileCapped(path, max_bytes, "image");
  } catch (const common::FileError& e) {
    throw InputError(e.what());
  }
  return parsePgm(std::move(bytes), path, max_pixels);
}

PgmImage parsePgm(std::string bytes, const std::string& path, std::int64_t max_pixels) {
  Reader r(path, std::move(bytes));
  if (r.remaining() < 2 || r.data()[0] != 'P' || (r.data()[1] != '5' && r.data()[1] != '2')) {
    r.fail("not a PGM image: the file must start with 'P5' (binary) or 'P2' (ASCII)");
  }
  const bool binary = r.data()[1] == '5';
  r.advance(2);
  if (r.remaining() > 0 && !std::isspace(r.byte(r.pos())) && r.data()[r.pos()] != '#') {
    r.fail("not a PGM image: whitespace expected after the magic number");
  }
  constexpr long kMaxSide = 1 << 20;
  PgmImage img;
  img.width = static_cast<int>(r.readNumber("width", kMaxSide));
  img.height = static_cast<int>(r.readNumber("height", kMaxSide));
  img.maxval = static_cast<int>(r.readNumber("maxval", 65535));
  if (img.width == 0 || img.height == 0) {
    r.fail("image size " + std::to_string(img.width) + " x " + std::to_string(img.height) + ": both must be positive");
  }
  if (img.maxval == 0) r.fail("maxval is 0: must be in 1..65535");
  if (static_cast<std::int64_t>(img.width) * img.height > max_pixels) {
    r.fail("image size " + std::to_string(img.width) + " x " + std::to_string(img.height) + ": more than the limit of " +
           std::to_string(max_pixels) + " pixels");
  }
  const std::size_t count = static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height);
  const std::string size = std::to_string(img.width) + " x " + std::to_string(img.height);

  if (binary) {
    if (r.remaining() == 0) r.fail("truncated: no pixel data after the header");
    if (!std::isspace(r.byte(r.pos()))) r.fail("a single whitespace byte must follow maxval in a P5 header");
    r.advance(1);  // exactly one whitespace byte ends the header
    const std::size_t bytes_per = img.maxval > 255 ? 2 : 1;
    if (r.remaining() / bytes_per < count) {
      r.fail("truncated pixel data: " + size + " pixels of " + std::to_string(bytes_per) + " byte(s) need " +
             std::to_string(count * bytes_per) + " bytes, the file has " + std::to_string(r.remaining()));
    }
    img.samples.resize(count);
    const std::size_t base = r.pos();
    for (std::size_t i = 0; i < count; ++i) {
      const uint16_t v = bytes_per == 1 ? r.byte(base + i)
                                        : static_cast<uint16_t>((r.byte(base + 2 * i) << 8) | r.byte(base + 2 * i + 1));
      if (v > img.maxval) {
        r.fail("pixel " + std::to_string(i) + " has value " + std::to_string(v) + ", above maxval " +
               std::to_string(img.maxval));
      }
      img.samples[i] = v;
    }
    return img;
  }

  // ASCII: each sample needs at least one digit and one separator, so a short file is caught before allocating.
  if (r.remaining() < 2 * count - 1) {
    r.fail("truncated pixel data: " + size + " pixels need at least " + std::to_string(2 * count - 1) +
           " more characters, the file has " + std::to_string(r.remaining()));
  }
  img.samples.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    r.skipSpaceAndComments();
    if (r.remaining() == 0) {
      r.fail("truncated pixel data: " + size + " pixels expected, the file ends after " + std::to_string(i));
    }
    const long v = r.readNumber("pixel value", 65535);
    if (v > img.maxval) {
      r.fail("pixel " + std::to_string(i) + " has value " + std::to_string(v) + ", above maxval " +
             std::to_string(img.maxval));
    }
    img.samples[i] = static_cast<uint16_t>(v);
  }
  return img;
}

}  // namespace g2t::io
