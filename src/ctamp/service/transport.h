#pragma once

// The transports of `ctamp serve`: newline-delimited JSON on stdin/stdout, or on a listening
// socket (TCP, or a Unix socket with owner-only permissions) with one reader thread per
// client. Every read waits on the client and on a WakePipe, so that SIGTERM, SIGINT or a
// `shutdown` request stops the server cleanly: no new lines are read, the Server answers
// what it holds (Server::Stop), then the sockets close.

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>

#include "ctamp/service/server.h"

namespace ctamp::service {

/// A self-pipe. Wake() is async-signal-safe; once woken, fd() stays readable for good, so
/// that every poller sees it.
class WakePipe {
 public:
  /// @throws std::system_error when no pipe can be made.
  WakePipe();
  ~WakePipe();
  WakePipe(const WakePipe&) = delete;
  WakePipe& operator=(const WakePipe&) = delete;

  /// Wakes every poller. Callable from a signal handler.
  void Wake() noexcept;
  /// The end to poll for reading.
  int fd() const { return read_fd_; }
  /// True once woken.
  bool woken() const { return woken_.load(); }

 private:
  int read_fd_ = -1;
  int write_fd_ = -1;
  std::atomic<bool> woken_{false};
};

/// Makes SIGTERM and SIGINT wake `pipe` (it must outlive the process's serving) and ignores
/// SIGPIPE, so that a client that went away is a failed write, not the end of the server.
void WakeOnStopSignals(WakePipe* pipe);

/// Reads newline-terminated lines from a file descriptor, each at most `max_bytes` long
/// (without its newline; a trailing '\r' is dropped).
class LineReader {
 public:
  /// What Next found.
  enum class Event {
    kLine,       ///< a line, in *line
    kOversized,  ///< a line longer than max_bytes, skipped up to its newline
    kEnd,        ///< end of input (a last line without newline is returned first)
    kWoken,      ///< the wake fd became readable
    kError,      ///< a read error (the client reset the connection)
  };
  /// Borrows both descriptors.
  LineReader(int fd, int wake_fd, std::size_t max_bytes);
  /// Blocks for the next event.
  Event Next(std::string* line);

 private:
  int fd_;
  int wake_fd_;
  std::size_t max_bytes_;
  std::string buffer_;
  std::size_t scanned_ = 0;  // bytes of buffer_ known to hold no newline
  bool skipping_ = false;    // inside an oversized line
  bool eof_ = false;
};

/// Where `ctamp serve --listen` listens.
struct ListenAddress {
  enum class Kind { kTcp, kUnix };
  Kind kind = Kind::kTcp;
  std::string host;            ///< numeric IPv4 or IPv6 address (TCP)
  int port = 0;                ///< 0: any free port (TCP)
  std::filesystem::path path;  ///< the socket file (Unix)
  /// Loopback (127.0.0.0/8, ::1) or a Unix socket: reachable from this machine only.
  bool local = true;
};

/// Parses `--listen`: `HOST:PORT` with a numeric IPv4 address, `[IPv6]:PORT`,
/// `localhost:PORT` (127.0.0.1), `unix:PATH`, or a PATH holding a '/'. No name lookup.
/// @throws InputError naming --listen.
ListenAddress ParseListenAddress(const std::string& text);

/// Options of the transports.
struct TransportOptions {
  /// Longest request line accepted, bytes; a longer one is answered kInvalidRequest.
  std::size_t max_request_bytes = 1 << 20;
  /// Clients served at once (sockets); one more gets a kBusy answer and is closed.
  int max_clients = 64;
  /// Seconds running requests get to finish when the server stops.
  double grace_s = 5;
  /// Seconds a write to a client may block (a client that reads nothing) before the
  /// client is dropped.
  double send_timeout_s = 30;
  /// Called once the socket listens, with its address (`127.0.0.1:PORT`, the port chosen
  /// when 0 was asked, or `unix:PATH`).
  std::function<void(const std::string&)> on_listening;
};

/// Serves one client on `in_fd`/`out_fd` (stdin/stdout) until end of input (after every
/// request has been answered), a `shutdown` request, or `wake`; then stops `server`.
void ServeStdio(Server& server, WakePipe& wake, const TransportOptions& options, int in_fd = 0,
                int out_fd = 1);

/// Listens on `address` and serves every client on its own thread until a `shutdown` request
/// or `wake`; then stops `server`, closes the clients and, for a Unix socket, removes it.
/// A Unix socket is created with mode 0600 (owner only); an existing socket file at its
/// path is replaced, any other file is refused.
/// @throws InputError when the address cannot be bound (in use, bad path).
void ServeListener(Server& server, WakePipe& wake, const ListenAddress& address,
                   const TransportOptions& options);

}  // namespace ctamp::service
