#pragma once

// The JSON-RPC server without its transport: a pool of workers behind a bounded queue, a
// deadline per request, `$/cancel`, `shutdown`, and the token check. A transport (stdio, TCP,
// Unix socket: transport.h) hands it each line of a client through HandleLine and gives it a
// Connection to write the answers to; each request with an id gets exactly one answer.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "ctamp/service/dispatcher.h"
#include "ctamp/service/rpc.h"

namespace ctamp::service {

/// A client: where its answers go.
class Connection {
 public:
  virtual ~Connection() = default;
  /// Writes one answer line (the newline is the connection's). Called from any thread;
  /// implementations serialise the writes. A write to a closed client is dropped.
  virtual void Send(const std::string& line) = 0;
};

/// Options of a Server.
struct ServerOptions {
  /// Worker threads; 0: one per hardware thread.
  int workers = 0;
  /// Requests waiting for a worker at most; one more is answered kBusy. >= 1.
  int queue_capacity = 64;
  /// Seconds from receipt by which a request is answered, unless its `deadline` parameter
  /// asks for less: then it is answered kDeadlineExceeded, and a running search is stopped.
  double deadline_s = 600;
  /// Nesting bound of a request line (the transport bounds its length).
  ParseLimits parse;
  /// When not empty, every request carries it as params.token; others get kUnauthorized.
  std::string token;
  /// See DispatchOptions.
  DispatchOptions dispatch;

  /// @throws InputError naming the option for impossible values.
  void Validate() const;
};

/// Counts since the start, for tests and reports.
struct ServerStats {
  std::uint64_t lines = 0;      ///< lines handled (HandleLine and HandleOversized)
  std::uint64_t answers = 0;    ///< answer lines sent
  std::uint64_t busy = 0;       ///< requests refused because the queue was full
  std::uint64_t cancelled = 0;  ///< requests answered kCancelled
  std::uint64_t expired = 0;    ///< requests answered kDeadlineExceeded
};

/// The server. Thread-safe: any number of transport threads may call HandleLine at once.
class Server {
 public:
  /// Starts the workers. `methods` must not hold `$/cancel` or `shutdown`, which the server
  /// answers itself.
  /// @throws InputError when the options are invalid.
  Server(MethodTable methods, const ServerOptions& options);
  /// Stop(0).
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// Handles one line from `connection`: malformed lines, unknown methods, a wrong token,
  /// `$/cancel` and `shutdown` are answered at once; other requests are queued (or answered
  /// kBusy when the queue is full, kShuttingDown after Stop began).
  void HandleLine(const std::shared_ptr<Connection>& connection, std::string_view line);
  /// Answers a line the transport cut because it exceeded `limit` bytes (kInvalidRequest,
  /// id null: the id cannot be read).
  void HandleOversized(const std::shared_ptr<Connection>& connection, std::size_t limit);
  /// Blocks until every request of `connection` is answered (its client closed its input).
  void WaitIdle(const Connection* connection);
  /// The client is gone: its queued and running requests are stopped, their answers dropped.
  void Disconnect(const Connection* connection);

  /// Called (once, from a reader thread) after the answer to a `shutdown` request was sent.
  void OnShutdownRequest(std::function<void()> callback);
  /// Stops: new requests get kShuttingDown, queued ones too; running ones get `grace_s`
  /// seconds to finish before they are stopped (and answered kShuttingDown); then the workers
  /// end. Idempotent.
  void Stop(double grace_s);

  /// The counts so far.
  ServerStats Stats() const;

 private:
  struct Job;
  struct Batch;
  struct State;

  void Deliver(const std::shared_ptr<Connection>& connection, const std::shared_ptr<Batch>& batch,
               bool notification, const Json& answer);
  void ReleaseBatch(const std::shared_ptr<Connection>& connection,
                    const std::shared_ptr<Batch>& batch);
  void Finish(const std::shared_ptr<Job>& job, const Json& answer);
  void Admit(const std::shared_ptr<Connection>& connection, Request request,
             const std::shared_ptr<Batch>& batch);
  void Cancel(const Connection* connection, const Json& params);
  bool TokenMatches(const Json& params) const;
  void WorkerLoop();
  void WatchdogLoop();

  const MethodTable methods_;
  const ServerOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable work_cv_;         // a job was queued, or stopping
  std::condition_variable watchdog_cv_;     // a deadline was added, or stopping
  std::condition_variable idle_cv_;         // a job finished
  std::deque<std::shared_ptr<Job>> queue_;  // waiting for a worker, oldest first
  /// Every unanswered job by its sequence number.
  std::map<std::uint64_t, std::shared_ptr<Job>> pending_;
  std::uint64_t next_seq_ = 0;
  bool stopping_ = false;
  std::function<void()> on_shutdown_;
  std::atomic<bool> shutdown_requested_{false};
  std::atomic<std::uint64_t> lines_{0}, answers_{0}, busy_{0}, cancelled_{0}, expired_{0};
  std::mutex stop_mutex_;  // held through Stop
  std::vector<std::thread> workers_;
  std::thread watchdog_;
};

}  // namespace ctamp::service
