#include "ctamp/kinmap/binary_io.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <sstream>

#define XXH_INLINE_ALL
#include <xxhash.h>

namespace ctamp::binary_io {

MappedFile::MappedFile(const std::filesystem::path& path, std::string_view kind) {
  const std::string file = path.string();
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(file, 0, "", "cannot open the " + std::string(kind) + " file");
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    ::close(fd);
    throw InputError(file, 0, "", "read error");
  }
  size_ = static_cast<std::size_t>(st.st_size);
  if (size_ > 0) {
    // The mapping outlives the descriptor.
    void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    ::close(fd);
    if (p == MAP_FAILED) throw InputError(file, 0, "", "cannot map the file into memory");
    data_ = static_cast<const char*>(p);
  } else {
    ::close(fd);
  }
}

MappedFile::~MappedFile() {
  if (data_ != nullptr) ::munmap(const_cast<char*>(data_), size_);
}

std::uint64_t Crc32(const char* data, std::size_t size) {
  return static_cast<std::uint32_t>(
      crc32_z(crc32_z(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(data), size));
}

std::uint64_t Xxh3(const char* data, std::size_t size) { return XXH3_64bits(data, size); }

std::string Hex(std::uint64_t v) {
  std::ostringstream s;
  s << "0x" << std::hex << v;
  return s.str();
}

}  // namespace ctamp::binary_io
