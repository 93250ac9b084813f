// Binary blocks of a learner's model payload (payload version 2,
// docs/learning.md "Model files"): numbers as raw little-endian arrays
// instead of text, a third of the bytes and no parsing. After the payload's
// text line (magic, version, sizes) comes one section:
//
//   "AGVB"  u32 byte-order mark 0x01020304  u64 block count
//   then per block:
//   tag (4 ASCII bytes: "u32 ", "u64 ", "f32 ", "f64 ")  u32 bytes per element
//   u64 rows  u64 cols  u64 data bytes (= rows x cols x bytes per element)
//   data: rows x cols elements, column-major (Eigen's order)
//
// every integer and element little-endian. The reader refuses anything that
// does not add up, naming the payload offset: another tag or shape than the
// caller expects, counts whose product is not the data bytes, data beyond
// the payload's end, fewer or more blocks than declared, bytes after the last
// block, a float that is not finite. Nothing is allocated for a count before
// it is checked against the bytes left (model_payload_limits.hpp).
#pragma once

#include "model_payload_limits.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace agvsim::model_payload {

struct FormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr std::array<char, 4> kSectionMagic = {'A', 'G', 'V', 'B'};
inline constexpr std::uint32_t kByteOrderMark = 0x01020304;
// The mark as a little-endian reader sees a big-endian writer's.
inline constexpr std::uint32_t kSwappedByteOrderMark = 0x04030201;
inline constexpr std::size_t kSectionHeaderBytes = 16;
inline constexpr std::size_t kBlockHeaderBytes = 32;

template <class T>
constexpr std::array<char, 4> block_tag() {
  if constexpr (std::is_same_v<T, std::uint32_t>) return {'u', '3', '2', ' '};
  if constexpr (std::is_same_v<T, std::uint64_t>) return {'u', '6', '4', ' '};
  if constexpr (std::is_same_v<T, float>) return {'f', '3', '2', ' '};
  if constexpr (std::is_same_v<T, double>) return {'f', '6', '4', ' '};
}

// Writes `count` values as little-endian bytes whatever the machine's order.
template <class T>
void write_little_endian(std::ostream& out, const T* values, std::size_t count) {
  static_assert(sizeof(T) == 4 || sizeof(T) == 8);
  if constexpr (std::endian::native == std::endian::little) {
    out.write(reinterpret_cast<const char*>(values), static_cast<std::streamsize>(count * sizeof(T)));
  } else {
    for (std::size_t i = 0; i < count; ++i) {
      unsigned char bytes[sizeof(T)];
      std::memcpy(bytes, &values[i], sizeof(T));
      for (std::size_t b = 0; b < sizeof(T) / 2; ++b) std::swap(bytes[b], bytes[sizeof(T) - 1 - b]);
      out.write(reinterpret_cast<const char*>(bytes), sizeof(T));
    }
  }
}

// Writes a section of exactly the declared number of blocks.
class BlockWriter {
 public:
  BlockWriter(std::ostream& out, std::uint64_t blocks) : out_(&out), declared_(blocks) {
    out.write(kSectionMagic.data(), kSectionMagic.size());
    write_little_endian(out, &kByteOrderMark, 1);
    write_little_endian(out, &blocks, 1);
  }

  template <class T>
  void write(const T* data, std::uint64_t rows, std::uint64_t cols) {
    if (written_ == declared_) throw std::logic_error("more model payload blocks than declared");
    ++written_;
    constexpr auto tag = block_tag<T>();
    const std::uint32_t element_bytes = sizeof(T);
    const std::uint64_t bytes = rows * cols * sizeof(T);
    out_->write(tag.data(), tag.size());
    write_little_endian(*out_, &element_bytes, 1);
    write_little_endian(*out_, &rows, 1);
    write_little_endian(*out_, &cols, 1);
    write_little_endian(*out_, &bytes, 1);
    write_little_endian(*out_, data, rows * cols);
  }

  // Throws when fewer blocks were written than declared, or the stream failed.
  void finish() const {
    if (written_ != declared_) throw std::logic_error("fewer model payload blocks than declared");
    if (!*out_) throw std::runtime_error("cannot write the model payload");
  }

 private:
  std::ostream* out_;
  std::uint64_t declared_;
  std::uint64_t written_ = 0;
};

struct BlockShape {
  std::uint64_t rows = 0;
  std::uint64_t cols = 0;
};

// Reads a section written by BlockWriter from the stream's position to the
// payload's end.
class BlockReader {
 public:
  explicit BlockReader(std::istream& in) : in_(&in), offset_(position(in)), end_(offset_ + bytes_left(in)) {
    char magic[4] = {};
    if (!in.read(magic, sizeof magic) || std::memcmp(magic, kSectionMagic.data(), sizeof magic) != 0) {
      fail(offset_, "expected the binary section ('AGVB')");
    }
    offset_ += sizeof magic;
    const auto mark = scalar<std::uint32_t>("the byte-order mark");
    if (mark != kByteOrderMark) {
      fail(offset_ - 4, mark == kSwappedByteOrderMark
                            ? std::string("the section is big-endian; agvsim writes and reads little-endian")
                            : "bad byte-order mark " + std::to_string(mark));
    }
    declared_ = scalar<std::uint64_t>("the block count");
    if (declared_ > left() / kBlockHeaderBytes) {
      fail(offset_ - 8, "the section declares " + std::to_string(declared_) + " blocks but only " +
                            std::to_string(left()) + " bytes follow (a block takes at least " +
                            std::to_string(kBlockHeaderBytes) + ")");
    }
  }

  std::uint64_t declared_blocks() const { return declared_; }
  std::uint64_t offset() const { return offset_; }

  // The next block's shape; throws unless it holds elements of type T whose
  // counts add up and fit in the payload. `what` names the block in errors.
  template <class T>
  BlockShape next(std::string_view what) {
    const std::uint64_t start = offset_;
    if (read_ == declared_) {
      fail(start, std::string(what) + ": the section declares only " + std::to_string(declared_) + " blocks");
    }
    ++read_;
    what_ = std::string(what);
    char tag[4] = {};
    need(sizeof tag, "the block's tag");
    in_->read(tag, sizeof tag);
    offset_ += sizeof tag;
    constexpr auto expected = block_tag<T>();
    if (std::memcmp(tag, expected.data(), sizeof tag) != 0) {
      fail(start, what_ + ": a '" + printable(tag) + "' block where '" + printable(expected.data()) + "' belongs");
    }
    const auto element_bytes = scalar<std::uint32_t>("the element size");
    if (element_bytes != sizeof(T)) {
      fail(start, what_ + ": " + std::to_string(element_bytes) + " bytes per element for a '" +
                      printable(expected.data()) + "' block");
    }
    BlockShape shape;
    shape.rows = scalar<std::uint64_t>("the row count");
    shape.cols = scalar<std::uint64_t>("the column count");
    const auto bytes = scalar<std::uint64_t>("the data size");
    const std::uint64_t max_elements = left() / sizeof(T);
    const std::string elements = std::to_string(shape.rows) + " x " + std::to_string(shape.cols) + " elements of " +
                                 std::to_string(sizeof(T)) + " bytes";
    if (shape.cols != 0 && shape.rows > max_elements / shape.cols) {
      fail(start, what_ + ": " + elements + " do not fit in the " + std::to_string(left()) + " bytes left");
    }
    if (bytes != shape.rows * shape.cols * sizeof(T)) {
      fail(start, what_ + ": " + elements + " make " + std::to_string(shape.rows * shape.cols * sizeof(T)) +
                      " bytes, the block declares " + std::to_string(bytes));
    }
    pending_ = bytes;
    return shape;
  }

  // Reads the data of the block next() just announced into `out`, which
  // holds rows x cols elements.
  template <class T>
  void data(T* out, BlockShape shape) {
    const std::uint64_t start = offset_;
    const std::size_t count = static_cast<std::size_t>(shape.rows * shape.cols);
    if (pending_ != count * sizeof(T)) throw std::logic_error("block data read without its header");
    pending_ = 0;
    if (!in_->read(reinterpret_cast<char*>(out), static_cast<std::streamsize>(count * sizeof(T)))) {
      fail(start, what_ + ": the payload ends inside the block's data");
    }
    offset_ += count * sizeof(T);
    if constexpr (std::endian::native != std::endian::little) {
      for (std::size_t i = 0; i < count; ++i) out[i] = swapped(out[i]);
    }
    if constexpr (std::is_floating_point_v<T>) {
      // Sums of the bits that mark infinities and NaNs, vectorised; the
      // element is looked for only when there is one.
      using Bits = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
      constexpr Bits exponent = static_cast<Bits>(sizeof(T) == 4 ? 0x7f800000ULL : 0x7ff0000000000000ULL);
      bool all_finite = true;
      for (std::size_t i = 0; i < count; ++i) all_finite &= (std::bit_cast<Bits>(out[i]) & exponent) != exponent;
      if (!all_finite) {
        std::size_t i = 0;
        while (std::isfinite(out[i])) ++i;
        fail(start + i * sizeof(T), what_ + ": element (" + std::to_string(i % shape.rows) + ", " +
                                        std::to_string(i / shape.rows) + ") is not a finite number");
      }
    }
  }

  // A block of exactly rows x cols elements of type T read into `out`.
  template <class T>
  void exact(T* out, std::uint64_t rows, std::uint64_t cols, std::string_view what) {
    data(out, exact_shape<T>(rows, cols, what));
  }

  // The same into a new vector, allocated only once the block's header says
  // it is that shape and its data is in the payload.
  template <class T>
  std::vector<T> exact_vector(std::uint64_t rows, std::uint64_t cols, std::string_view what) {
    const BlockShape shape = exact_shape<T>(rows, cols, what);
    std::vector<T> values(static_cast<std::size_t>(shape.rows * shape.cols));
    data(values.data(), shape);
    return values;
  }

  // A block of `rows` rows and any column count (checked by next()).
  template <class T>
  std::vector<T> columns(std::uint64_t rows, std::string_view what) {
    const std::uint64_t start = offset_;
    const BlockShape shape = next<T>(what);
    if (shape.rows != rows) {
      fail(start, what_ + ": " + std::to_string(shape.rows) + " rows where the model has " + std::to_string(rows));
    }
    std::vector<T> values(static_cast<std::size_t>(shape.rows * shape.cols));
    data(values.data(), shape);
    return values;
  }

  // A column block (rows x 1) of at most `max_rows` elements.
  template <class T>
  std::vector<T> column(std::uint64_t max_rows, std::string_view what) {
    const std::uint64_t start = offset_;
    const BlockShape shape = next<T>(what);
    if (shape.cols != 1 || shape.rows > max_rows) {
      fail(start, what_ + ": shape " + std::to_string(shape.rows) + " x " + std::to_string(shape.cols) +
                      " where the model has a column of at most " + std::to_string(max_rows));
    }
    std::vector<T> values(static_cast<std::size_t>(shape.rows));
    data(values.data(), shape);
    return values;
  }

  // Throws unless every declared block was read. With `at_end`, also unless
  // the payload ends here.
  void finish(bool at_end) {
    if (read_ != declared_) {
      fail(offset_, "the section declares " + std::to_string(declared_) + " blocks, the model has " +
                        std::to_string(read_));
    }
    if (at_end && offset_ != end_) {
      fail(offset_, std::to_string(end_ - offset_) + " bytes after the last block");
    }
  }

  [[noreturn]] static void fail(std::uint64_t offset, const std::string& message) {
    throw FormatError("payload byte " + std::to_string(offset) + ": " + message);
  }

 private:
  template <class T>
  BlockShape exact_shape(std::uint64_t rows, std::uint64_t cols, std::string_view what) {
    const std::uint64_t start = offset_;
    const BlockShape shape = next<T>(what);
    if (shape.rows != rows || shape.cols != cols) {
      fail(start, what_ + ": shape " + std::to_string(shape.rows) + " x " + std::to_string(shape.cols) +
                      " where the model has " + std::to_string(rows) + " x " + std::to_string(cols));
    }
    return shape;
  }
  static std::uint64_t position(std::istream& in) {
    const auto here = in.tellg();
    return here < 0 ? 0 : static_cast<std::uint64_t>(here);
  }
  std::uint64_t left() const { return end_ - offset_; }
  void need(std::uint64_t bytes, std::string_view what) const {
    if (bytes > left()) {
      fail(offset_, what_ + (what_.empty() ? "" : ": ") + "the payload ends before " + std::string(what));
    }
  }
  template <class T>
  static T swapped(T value) {
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    for (std::size_t b = 0; b < sizeof(T) / 2; ++b) std::swap(bytes[b], bytes[sizeof(T) - 1 - b]);
    std::memcpy(&value, bytes, sizeof(T));
    return value;
  }
  template <class T>
  T scalar(std::string_view what) {
    need(sizeof(T), what);
    T value{};
    in_->read(reinterpret_cast<char*>(&value), sizeof(T));
    offset_ += sizeof(T);
    if constexpr (std::endian::native != std::endian::little) value = swapped(value);
    return value;
  }
  static std::string printable(const char* tag) {
    std::string text;
    for (int i = 0; i < 4; ++i) {
      const auto c = static_cast<unsigned char>(tag[i]);
      text += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
    }
    return text;
  }

  std::istream* in_;
  std::uint64_t offset_;
  std::uint64_t end_;
  std::uint64_t declared_ = 0;
  std::uint64_t read_ = 0;
  std::uint64_t pending_ = 0;
  std::string what_;
};

}  // namespace agvsim::model_payload
