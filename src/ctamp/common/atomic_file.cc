#include "ctamp/common/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <random>

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

std::string HostName() {
  char name[256] = {};
  if (::gethostname(name, sizeof(name) - 1) != 0 || name[0] == '\0') return "host";
  std::string s(name);
  for (char& c : s) {
    if (c == '/' || c == '.') c = '_';
  }
  return s;
}

// Closes the descriptor and removes the temporary file unless released.
class TempFile {
 public:
  TempFile(std::filesystem::path path, int fd) : path_(std::move(path)), fd_(fd) {}
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!released_) {
      std::error_code ec;
      std::filesystem::remove(path_, ec);
    }
  }
  int fd() const { return fd_; }
  bool Close() {
    const int fd = fd_;
    fd_ = -1;
    return ::close(fd) == 0;
  }
  void Release() { released_ = true; }

 private:
  std::filesystem::path path_;
  int fd_;
  bool released_ = false;
};

}  // namespace

std::filesystem::path UniqueTempPath(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  static const std::string host = HostName();
  thread_local std::mt19937_64 rng{std::random_device{}()};
  char random[17];
  std::snprintf(random, sizeof(random), "%016llx", static_cast<unsigned long long>(rng()));
  std::filesystem::path tmp = path;
  tmp += ".tmp." + host + "." + std::to_string(::getpid()) + "." +
         std::to_string(counter.fetch_add(1)) + "." + random;
  return tmp;
}

void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  const std::string where = path.string();
  std::error_code ec;
  if (path.has_parent_path()) {
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec) throw InputError(where, 0, "", "cannot create the folder: " + ec.message());
  }
  const std::filesystem::path tmp = UniqueTempPath(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw InputError(where, 0, "", "cannot write " + tmp.string() + ": " + std::strerror(errno));
  }
  TempFile file(tmp, fd);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(file.fd(), bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      throw InputError(
          where, 0, "",
          "cannot write " + tmp.string() + ": " + std::strerror(errno) + " (disk full?)");
    }
    done += static_cast<std::size_t>(n);
  }
  if (!file.Close()) {
    throw InputError(where, 0, "", "cannot write " + tmp.string() + ": " + std::strerror(errno));
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec)
    throw InputError(where, 0, "", "cannot rename the temporary file into place: " + ec.message());
  file.Release();
}

}  // namespace ctamp
