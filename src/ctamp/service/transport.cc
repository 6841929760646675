#include "ctamp/service/transport.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstring>
#include <list>
#include <memory>
#include <mutex>
#include <system_error>
#include <thread>

#include "ctamp/common/error.h"

namespace ctamp::service {
namespace {

namespace fs = std::filesystem;

std::atomic<WakePipe*> g_signal_pipe{nullptr};

void OnStopSignal(int) {
  WakePipe* pipe = g_signal_pipe.load();
  if (pipe != nullptr) pipe->Wake();
}

/// One client's answers, written to a descriptor: a socket (send, no SIGPIPE) or a pipe.
class FdConnection : public Connection {
 public:
  FdConnection(int fd, bool socket, bool owns) : fd_(fd), socket_(socket), owns_(owns) {}
  ~FdConnection() override {
    if (owns_) ::close(fd_);
  }
  void Send(const std::string& line) override {
    const std::lock_guard lock(mutex_);
    if (closed_) return;
    std::string out = line + "\n";
    std::size_t done = 0;
    while (done < out.size()) {
      const ssize_t n = socket_ ? ::send(fd_, out.data() + done, out.size() - done, MSG_NOSIGNAL)
                                : ::write(fd_, out.data() + done, out.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        // Gone, or not reading within the send timeout: drop the client; its reader sees the
        // end of the connection.
        closed_ = true;
        if (socket_) ::shutdown(fd_, SHUT_RDWR);
        return;
      }
      done += static_cast<std::size_t>(n);
    }
  }
  int fd() const { return fd_; }

 private:
  const int fd_;
  const bool socket_;
  const bool owns_;
  std::mutex mutex_;
  bool closed_ = false;
};

InputError ListenError(const std::string& what) {
  return InputError("--listen", 0, "listen", what);
}

int BindTcp(const ListenAddress& address) {
  sockaddr_storage storage{};
  socklen_t length = 0;
  int family = AF_INET;
  if (address.host.find(':') != std::string::npos) {
    family = AF_INET6;
    auto* a6 = reinterpret_cast<sockaddr_in6*>(&storage);
    a6->sin6_family = AF_INET6;
    a6->sin6_port = htons(static_cast<std::uint16_t>(address.port));
    ::inet_pton(AF_INET6, address.host.c_str(), &a6->sin6_addr);
    length = sizeof(sockaddr_in6);
  } else {
    auto* a4 = reinterpret_cast<sockaddr_in*>(&storage);
    a4->sin_family = AF_INET;
    a4->sin_port = htons(static_cast<std::uint16_t>(address.port));
    ::inet_pton(AF_INET, address.host.c_str(), &a4->sin_addr);
    length = sizeof(sockaddr_in);
  }
  const int fd = ::socket(family, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw ListenError(std::string("cannot make a socket: ") + std::strerror(errno));
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  if (family == AF_INET6) ::setsockopt(fd, IPPROTO_IPV6, IPV6_V6ONLY, &one, sizeof(one));
  if (::bind(fd, reinterpret_cast<sockaddr*>(&storage), length) != 0 || ::listen(fd, 64) != 0) {
    const int e = errno;
    ::close(fd);
    throw ListenError("cannot listen on " + address.host + ":" + std::to_string(address.port) +
                      ": " + std::strerror(e));
  }
  return fd;
}

/// The port a bound TCP socket got.
int BoundPort(int fd) {
  sockaddr_storage storage{};
  socklen_t length = sizeof(storage);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&storage), &length);
  if (storage.ss_family == AF_INET6) {
    return ntohs(reinterpret_cast<sockaddr_in6*>(&storage)->sin6_port);
  }
  return ntohs(reinterpret_cast<sockaddr_in*>(&storage)->sin_port);
}

sockaddr_un UnixAddress(const fs::path& path) {
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  const std::string p = path.string();
  if (p.empty() || p.size() >= sizeof(a.sun_path)) {
    throw ListenError("a Unix socket path must have 1 to " +
                      std::to_string(sizeof(a.sun_path) - 1) + " bytes");
  }
  std::memcpy(a.sun_path, p.c_str(), p.size() + 1);
  return a;
}

int BindUnix(const fs::path& path) {
  const sockaddr_un a = UnixAddress(path);
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(path, ec);
  if (fs::exists(status)) {
    if (!fs::is_socket(status)) {
      throw ListenError("'" + path.string() + "' exists and is not a socket");
    }
    // A socket file: stale unless a server still answers on it.
    const int probe = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    const bool live =
        probe >= 0 && ::connect(probe, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) == 0;
    if (probe >= 0) ::close(probe);
    if (live) throw ListenError("a server already listens on '" + path.string() + "'");
    fs::remove(path, ec);
  }
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw ListenError(std::string("cannot make a socket: ") + std::strerror(errno));
  // Owner-only from the start: no moment in which another user could connect.
  const mode_t old_mask = ::umask(0177);
  const int bound = ::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof(a));
  const int e = errno;
  ::umask(old_mask);
  if (bound != 0 || ::chmod(path.c_str(), 0600) != 0 || ::listen(fd, 64) != 0) {
    const int e2 = bound != 0 ? e : errno;
    ::close(fd);
    throw ListenError("cannot listen on '" + path.string() + "': " + std::strerror(e2));
  }
  return fd;
}

bool IsLoopback(const std::string& host) {
  in_addr a4{};
  if (::inet_pton(AF_INET, host.c_str(), &a4) == 1) return (ntohl(a4.s_addr) >> 24) == 127;
  in6_addr a6{};
  if (::inet_pton(AF_INET6, host.c_str(), &a6) == 1) return IN6_IS_ADDR_LOOPBACK(&a6);
  return false;
}

/// Reads lines of `connection` until its end, an error or the wake; hands them to `server`.
void ReadClient(Server& server, const std::shared_ptr<FdConnection>& connection, int wake_fd,
                std::size_t max_bytes) {
  LineReader reader(connection->fd(), wake_fd, max_bytes);
  std::string line;
  for (;;) {
    switch (reader.Next(&line)) {
      case LineReader::Event::kLine:
        if (line.find_first_not_of(" \t") != std::string::npos) server.HandleLine(connection, line);
        break;
      case LineReader::Event::kOversized:
        server.HandleOversized(connection, max_bytes);
        break;
      case LineReader::Event::kEnd:
        server.WaitIdle(connection.get());
        return;
      case LineReader::Event::kError:
        server.Disconnect(connection.get());
        return;
      case LineReader::Event::kWoken:
        return;
    }
  }
}

}  // namespace

WakePipe::WakePipe() {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC | O_NONBLOCK) != 0) {
    throw std::system_error(errno, std::generic_category(), "pipe2");
  }
  read_fd_ = fds[0];
  write_fd_ = fds[1];
}

WakePipe::~WakePipe() {
  WakePipe* self = this;
  g_signal_pipe.compare_exchange_strong(self, nullptr);
  ::close(read_fd_);
  ::close(write_fd_);
}

void WakePipe::Wake() noexcept {
  woken_.store(true);
  const char byte = 1;
  [[maybe_unused]] const ssize_t n = ::write(write_fd_, &byte, 1);
}

void WakeOnStopSignals(WakePipe* pipe) {
  g_signal_pipe.store(pipe);
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGTERM, &action, nullptr);
  ::sigaction(SIGINT, &action, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

LineReader::LineReader(int fd, int wake_fd, std::size_t max_bytes)
    : fd_(fd), wake_fd_(wake_fd), max_bytes_(max_bytes) {}

LineReader::Event LineReader::Next(std::string* line) {
  for (;;) {
    const std::size_t newline = buffer_.find('\n', scanned_);
    if (newline != std::string::npos) {
      const bool oversized = skipping_ || newline > max_bytes_;
      if (!oversized) {
        line->assign(buffer_, 0, newline);
        if (!line->empty() && line->back() == '\r') line->pop_back();
      }
      buffer_.erase(0, newline + 1);
      scanned_ = 0;
      skipping_ = false;
      return oversized ? Event::kOversized : Event::kLine;
    }
    scanned_ = buffer_.size();
    if (buffer_.size() > max_bytes_) skipping_ = true;
    if (skipping_) {
      // Keep nothing of an oversized line: memory stays bounded whatever the client sends.
      buffer_.clear();
      scanned_ = 0;
    }
    if (eof_) {
      if (skipping_) {
        skipping_ = false;
        return Event::kOversized;
      }
      if (!buffer_.empty()) {
        line->swap(buffer_);
        buffer_.clear();
        scanned_ = 0;
        if (!line->empty() && line->back() == '\r') line->pop_back();
        return Event::kLine;
      }
      return Event::kEnd;
    }
    pollfd fds[2] = {{.fd = fd_, .events = POLLIN, .revents = 0},
                     {.fd = wake_fd_, .events = POLLIN, .revents = 0}};
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      return Event::kError;
    }
    if (fds[1].revents != 0) return Event::kWoken;
    char chunk[65536];
    const ssize_t n = ::read(fd_, chunk, sizeof(chunk));
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      return Event::kError;
    }
    if (n == 0) {
      eof_ = true;
      continue;
    }
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

ListenAddress ParseListenAddress(const std::string& text) {
  ListenAddress address;
  if (text.rfind("unix:", 0) == 0 || (text.find('/') != std::string::npos && text[0] != '[')) {
    address.kind = ListenAddress::Kind::kUnix;
    address.path = text.rfind("unix:", 0) == 0 ? text.substr(5) : text;
    UnixAddress(address.path);  // checks the length
    address.local = true;
    return address;
  }
  std::string host;
  std::string port;
  if (!text.empty() && text[0] == '[') {
    const auto close = text.find("]:");
    if (close == std::string::npos) throw ListenError("expected [IPv6]:PORT, got '" + text + "'");
    host = text.substr(1, close - 1);
    port = text.substr(close + 2);
  } else {
    const auto colon = text.rfind(':');
    if (colon == std::string::npos) {
      throw ListenError("expected HOST:PORT, [IPv6]:PORT or unix:PATH, got '" + text + "'");
    }
    host = text.substr(0, colon);
    port = text.substr(colon + 1);
  }
  if (host == "localhost") host = "127.0.0.1";
  in_addr a4{};
  in6_addr a6{};
  if (::inet_pton(AF_INET, host.c_str(), &a4) != 1 &&
      ::inet_pton(AF_INET6, host.c_str(), &a6) != 1) {
    throw ListenError("'" + host + "' is not a numeric IPv4 or IPv6 address (no name lookup)");
  }
  int value = -1;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (ec != std::errc() || end != port.data() + port.size() || value < 0 || value > 65535) {
    throw ListenError("the port must be an integer from 0 to 65535, got '" + port + "'");
  }
  address.host = host;
  address.port = value;
  address.local = IsLoopback(host);
  return address;
}

void ServeStdio(Server& server, WakePipe& wake, const TransportOptions& options, int in_fd,
                int out_fd) {
  server.OnShutdownRequest([&wake] { wake.Wake(); });
  const auto connection = std::make_shared<FdConnection>(out_fd, false, false);
  LineReader reader(in_fd, wake.fd(), options.max_request_bytes);
  std::string line;
  bool reading = true;
  while (reading) {
    switch (reader.Next(&line)) {
      case LineReader::Event::kLine:
        if (line.find_first_not_of(" \t") != std::string::npos) server.HandleLine(connection, line);
        break;
      case LineReader::Event::kOversized:
        server.HandleOversized(connection, options.max_request_bytes);
        break;
      case LineReader::Event::kEnd:
        server.WaitIdle(connection.get());
        reading = false;
        break;
      case LineReader::Event::kError:
      case LineReader::Event::kWoken:
        reading = false;
        break;
    }
  }
  server.Stop(options.grace_s);
}

void ServeListener(Server& server, WakePipe& wake, const ListenAddress& address,
                   const TransportOptions& options) {
  const bool unix_socket = address.kind == ListenAddress::Kind::kUnix;
  const int listen_fd = unix_socket ? BindUnix(address.path) : BindTcp(address);
  server.OnShutdownRequest([&wake] { wake.Wake(); });
  if (options.on_listening) {
    const bool v6 = address.host.find(':') != std::string::npos;
    options.on_listening(unix_socket ? "unix:" + address.path.string()
                         : v6 ? "[" + address.host + "]:" + std::to_string(BoundPort(listen_fd))
                              : address.host + ":" + std::to_string(BoundPort(listen_fd)));
  }
  struct Client {
    std::thread thread;
    std::shared_ptr<std::atomic<bool>> done;
  };
  std::list<Client> clients;
  const auto reap = [&clients] {
    for (auto it = clients.begin(); it != clients.end();) {
      if (it->done->load()) {
        it->thread.join();
        it = clients.erase(it);
      } else {
        ++it;
      }
    }
  };
  timeval send_timeout{};
  send_timeout.tv_sec = static_cast<time_t>(options.send_timeout_s);
  send_timeout.tv_usec =
      static_cast<suseconds_t>((options.send_timeout_s - std::floor(options.send_timeout_s)) * 1e6);
  for (;;) {
    pollfd fds[2] = {{.fd = listen_fd, .events = POLLIN, .revents = 0},
                     {.fd = wake.fd(), .events = POLLIN, .revents = 0}};
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (fds[1].revents != 0) break;
    const int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) {
      // Out of descriptors, or the client gave up: keep listening, without spinning.
      if (errno == EMFILE || errno == ENFILE)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    reap();
    ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &send_timeout, sizeof(send_timeout));
    auto connection = std::make_shared<FdConnection>(fd, true, true);
    if (static_cast<int>(clients.size()) >= options.max_clients) {
      connection->Send(
          Serialize(MakeError(nullptr, {.code = ErrorCode::kBusy,
                                        .message = "busy: " + std::to_string(options.max_clients) +
                                                   " clients are connected; try again later"})));
      continue;
    }
    auto done = std::make_shared<std::atomic<bool>>(false);
    std::thread thread([&server, &wake, connection = std::move(connection), done,
                        max = options.max_request_bytes] {
      ReadClient(server, connection, wake.fd(), max);
      done->store(true);
    });
    clients.push_back({std::move(thread), std::move(done)});
  }
  server.Stop(options.grace_s);
  wake.Wake();  // the readers of a `shutdown` request's server stop too
  for (Client& c : clients) c.thread.join();
  ::close(listen_fd);
  if (unix_socket) {
    std::error_code ec;
    fs::remove(address.path, ec);
  }
}

}  // namespace ctamp::service
