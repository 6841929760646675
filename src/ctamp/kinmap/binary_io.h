#pragma once

// The little-endian binary encoding of ctamp's map files (map_file.cc, map_shards.cc): a
// writer, a bounds-checked reader whose failures are InputErrors naming the file and field, a
// memory-mapped read of a whole file, and the checksums. Internal to the kinmap module.

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "ctamp/common/error.h"

namespace ctamp::binary_io {

static_assert(std::endian::native == std::endian::little,
              "the map files are little-endian and written with memcpy");

/// Longest string a reader accepts, so that a corrupted length cannot ask for gigabytes.
inline constexpr std::uint32_t kMaxStringBytes = 1 << 16;

/// Appends values, strings (u32 length, bytes) and arrays to a byte string.
class Writer {
 public:
  template <typename T>
  void Put(const T& value) {
    const auto* bytes = reinterpret_cast<const char*>(&value);
    out_.append(bytes, sizeof(T));
  }
  void PutString(const std::string& s) {
    Put(static_cast<std::uint32_t>(s.size()));
    out_.append(s);
  }
  template <typename T>
  void PutArray(const std::vector<T>& v) {
    out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  template <typename T>
  void PutArray(const T* data, std::size_t count) {
    out_.append(reinterpret_cast<const char*>(data), count * sizeof(T));
  }
  /// Zero bytes up to the next multiple of `alignment` from the start.
  void PadTo(std::size_t alignment) {
    out_.append((alignment - out_.size() % alignment) % alignment, '\0');
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

/// Reads what Writer wrote, throwing InputError(file, 0, field, "truncated ...") past the end.
class Reader {
 public:
  /// `file` names the data in messages; both must outlive the reader.
  Reader(const std::string& file, std::string_view data) : file_(file), data_(data) {}

  template <typename T>
  T Get(const char* field) {
    Need(sizeof(T), field);
    T value;
    std::memcpy(&value, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  std::string GetString(const char* field) {
    const auto n = Get<std::uint32_t>(field);
    if (n > kMaxStringBytes) Fail(field, "string length " + std::to_string(n) + " is too large");
    Need(n, field);
    std::string s(data_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  template <typename T>
  std::vector<T> GetArray(std::size_t count, const char* field) {
    Need(count * sizeof(T), field);
    std::vector<T> v(count);
    std::memcpy(v.data(), data_.data() + pos_, count * sizeof(T));
    pos_ += count * sizeof(T);
    return v;
  }
  /// Skips the zero bytes Writer::PadTo wrote; InputError when one is not zero.
  void SkipPadding(std::size_t alignment, const char* field) {
    const std::size_t n = (alignment - pos_ % alignment) % alignment;
    Need(n, field);
    for (std::size_t i = 0; i < n; ++i) {
      if (data_[pos_ + i] != '\0') Fail(field, "padding byte is not zero");
    }
    pos_ += n;
  }
  /// The address of `count` values at the current position (for a view of the data), after
  /// checking that they are there; the position moves past them.
  template <typename T>
  const T* GetView(std::size_t count, const char* field) {
    Need(count * sizeof(T), field);
    const T* p = reinterpret_cast<const T*>(data_.data() + pos_);
    pos_ += count * sizeof(T);
    return p;
  }
  double GetFinite(const char* field) {
    const double v = Get<double>(field);
    if (!std::isfinite(v)) Fail(field, "is not finite");
    return v;
  }
  std::size_t pos() const { return pos_; }
  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw InputError(file_, 0, field, what + " (at byte " + std::to_string(pos_) + ")");
  }

 private:
  void Need(std::size_t n, const char* field) const {
    if (n > data_.size() - pos_) {
      throw InputError(file_, 0, field,
                       "truncated at byte " + std::to_string(data_.size()) + " (needs " +
                           std::to_string(pos_ + n) + " bytes)");
    }
  }

  const std::string& file_;
  std::string_view data_;
  std::size_t pos_ = 0;
};

/// A read-only view of a whole file: memory-mapped, or empty for an empty file.
class MappedFile {
 public:
  /// @throws InputError naming the file when it cannot be opened or mapped.
  explicit MappedFile(const std::filesystem::path& path, std::string_view kind);
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  ~MappedFile();
  std::string_view bytes() const { return {data_ == nullptr ? "" : data_, size_}; }

 private:
  const char* data_ = nullptr;
  std::size_t size_ = 0;
};

/// zlib's CRC-32 (format version 2 of the map file).
std::uint64_t Crc32(const char* data, std::size_t size);
/// XXH3-64 of xxHash.
std::uint64_t Xxh3(const char* data, std::size_t size);
/// "0x..." in hex.
std::string Hex(std::uint64_t v);

}  // namespace ctamp::binary_io
