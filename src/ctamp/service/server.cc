#include "ctamp/service/server.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "ctamp/common/error.h"

namespace ctamp::service {

using Clock = std::chrono::steady_clock;

namespace {

/// Why a job was stopped before its handler's answer could stand.
enum class StopReason : int { kNone, kCancelled, kDeadline, kShutdown, kDisconnected };

RpcError ReasonError(StopReason reason) {
  switch (reason) {
    case StopReason::kCancelled:
      return {.code = ErrorCode::kCancelled, .message = "cancelled"};
    case StopReason::kDeadline:
      return {.code = ErrorCode::kDeadlineExceeded, .message = "the request's deadline passed"};
    case StopReason::kShutdown:
    case StopReason::kDisconnected:
    case StopReason::kNone:
      break;
  }
  return {.code = ErrorCode::kShuttingDown, .message = "the server is shutting down"};
}

/// Compares in time independent of where the strings differ.
bool ConstantTimeEqual(std::string_view a, std::string_view b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  const std::size_t n = std::max(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff |= x ^ y;
  }
  return diff == 0;
}

}  // namespace

struct Server::Job {
  std::shared_ptr<Connection> connection;
  Request request;
  std::shared_ptr<Batch> batch;
  std::uint64_t seq = 0;
  Clock::time_point deadline;
  bool running = false;  // popped by a worker (guarded by the server's mutex)
  std::atomic<bool> stop{false};
  std::atomic<StopReason> reason{StopReason::kNone};

  void StopWith(StopReason r) {
    StopReason expected = StopReason::kNone;
    if (reason.compare_exchange_strong(expected, r)) stop.store(true);
  }
};

/// The answers of one batch line, sent as one array when the last is in.
struct Server::Batch {
  std::mutex mutex;
  Json answers = Json::array();
  int remaining = 1;  // the admission itself holds one until every element is seen
};

void ServerOptions::Validate() const {
  if (workers < 0) throw InputError("--workers", 0, "workers", "must be >= 0");
  if (queue_capacity < 1) throw InputError("--queue", 0, "queue", "must be >= 1");
  if (!(deadline_s > 0) || !std::isfinite(deadline_s)) {
    throw InputError("--deadline", 0, "deadline", "must be a positive number of seconds");
  }
  if (parse.max_depth < 2) throw InputError("--max-depth", 0, "max_depth", "must be >= 2");
}

Server::Server(MethodTable methods, const ServerOptions& options)
    : methods_(std::move(methods)), options_(options) {
  options_.Validate();
  CTAMP_DEMAND(!methods_.contains("$/cancel") && !methods_.contains("shutdown"));
  int n = options_.workers;
  if (n == 0) n = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  for (int i = 0; i < n; ++i) workers_.emplace_back([this] { WorkerLoop(); });
  watchdog_ = std::thread([this] { WatchdogLoop(); });
}

Server::~Server() { Stop(0); }

bool Server::TokenMatches(const Json& params) const {
  if (options_.token.empty()) return true;
  const auto it = params.find("token");
  return it != params.end() && it->is_string() &&
         ConstantTimeEqual(it->get_ref<const std::string&>(), options_.token);
}

void Server::Deliver(const std::shared_ptr<Connection>& connection,
                     const std::shared_ptr<Batch>& batch, bool notification, const Json& answer) {
  if (notification) return;  // never answered, and never counted in a batch
  if (batch != nullptr) {
    {
      const std::lock_guard lock(batch->mutex);
      batch->answers.push_back(answer);
    }
    ReleaseBatch(connection, batch);
    return;
  }
  ++answers_;
  connection->Send(Serialize(answer));
}

void Server::ReleaseBatch(const std::shared_ptr<Connection>& connection,
                          const std::shared_ptr<Batch>& batch) {
  Json array;
  {
    const std::lock_guard lock(batch->mutex);
    if (--batch->remaining > 0 || batch->answers.empty()) return;
    array = std::move(batch->answers);
  }
  ++answers_;
  connection->Send(Serialize(array));
}

void Server::Finish(const std::shared_ptr<Job>& job, const Json& answer) {
  {
    const std::lock_guard lock(mutex_);
    // Whoever removes the job answers it, exactly once.
    if (pending_.erase(job->seq) == 0) return;
  }
  idle_cv_.notify_all();
  if (job->reason.load() == StopReason::kDisconnected) return;
  const auto error = answer.find("error");
  if (error != answer.end()) {
    const int code = (*error)["code"].get<int>();
    if (code == static_cast<int>(ErrorCode::kCancelled)) ++cancelled_;
    if (code == static_cast<int>(ErrorCode::kDeadlineExceeded)) ++expired_;
  }
  Deliver(job->connection, job->batch, job->request.notification, answer);
}

void Server::HandleLine(const std::shared_ptr<Connection>& connection, std::string_view line) {
  ++lines_;
  ParsedLine parsed = ParseLine(line, options_.parse);
  std::shared_ptr<Batch> batch;
  if (parsed.batch) batch = std::make_shared<Batch>();
  // In a batch, the admission's own count keeps the array open until every element is in.
  const auto deliver = [&](bool notification, const Json& answer) {
    if (batch != nullptr && !notification) {
      const std::lock_guard lock(batch->mutex);
      ++batch->remaining;
    }
    Deliver(connection, batch, notification, answer);
  };
  for (const Json& error : parsed.errors) deliver(false, error);
  bool shutdown = false;
  for (Request& request : parsed.requests) {
    if (!TokenMatches(request.params)) {
      deliver(request.notification,
              MakeError(request.id, {.code = ErrorCode::kUnauthorized,
                                     .message = "a valid params.token is required"}));
      continue;
    }
    request.params.erase("token");
    if (request.method == "$/cancel") {
      Cancel(connection.get(), request.params);
      deliver(request.notification, MakeResult(request.id, nullptr));
    } else if (request.method == "shutdown") {
      deliver(request.notification, MakeResult(request.id, Json::object()));
      shutdown = true;
    } else if (!methods_.contains(request.method)) {
      deliver(request.notification,
              MakeError(request.id, {.code = ErrorCode::kMethodNotFound,
                                     .message = "unknown method '" + request.method + "'"}));
    } else {
      Admit(connection, std::move(request), batch);
    }
  }
  if (batch != nullptr) ReleaseBatch(connection, batch);  // the admission's own count
  if (shutdown && !shutdown_requested_.exchange(true)) {
    std::function<void()> callback;
    {
      const std::lock_guard lock(mutex_);
      callback = on_shutdown_;
    }
    if (callback) callback();
  }
}

void Server::HandleOversized(const std::shared_ptr<Connection>& connection, std::size_t limit) {
  ++lines_;
  Deliver(connection, nullptr, false,
          MakeError(nullptr,
                    {.code = ErrorCode::kInvalidRequest,
                     .message = "the request is longer than " + std::to_string(limit) + " bytes"}));
}

void Server::Admit(const std::shared_ptr<Connection>& connection, Request request,
                   const std::shared_ptr<Batch>& batch) {
  const Clock::time_point now = Clock::now();
  double deadline_s = options_.deadline_s;
  const auto it = request.params.find("deadline");
  if (it != request.params.end()) {
    if (!it->is_number() || !(it->get<double>() > 0) || !std::isfinite(it->get<double>())) {
      if (batch != nullptr && !request.notification) {
        const std::lock_guard lock(batch->mutex);
        ++batch->remaining;
      }
      Deliver(connection, batch, request.notification,
              MakeError(request.id, {.code = ErrorCode::kInvalidParams,
                                     .message = "deadline: expected a positive number of seconds",
                                     .data = Json{{"field", "deadline"}}}));
      return;
    }
    deadline_s = std::min(deadline_s, it->get<double>());
    request.params.erase(it);
  }
  auto job = std::make_shared<Job>();
  job->connection = connection;
  job->batch = batch;
  job->deadline =
      now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(deadline_s));
  const bool notification = request.notification;
  const Json id = request.id;
  job->request = std::move(request);
  std::optional<RpcError> refusal;
  {
    const std::lock_guard lock(mutex_);
    if (stopping_) {
      refusal = ReasonError(StopReason::kShutdown);
    } else if (static_cast<int>(queue_.size()) >= options_.queue_capacity) {
      refusal = RpcError{.code = ErrorCode::kBusy,
                         .message = "busy: " + std::to_string(queue_.size()) +
                                    " requests are waiting; try again later"};
      ++busy_;
    } else if (!notification && std::any_of(pending_.begin(), pending_.end(), [&](const auto& p) {
                 return p.second->connection == connection && !p.second->request.notification &&
                        p.second->request.id == id;
               })) {
      refusal = RpcError{.code = ErrorCode::kInvalidRequest,
                         .message = "the id is already used by an unanswered request"};
    } else {
      job->seq = next_seq_++;
      pending_.emplace(job->seq, job);
      queue_.push_back(job);
      if (batch != nullptr && !notification) {
        const std::lock_guard batch_lock(batch->mutex);
        ++batch->remaining;
      }
    }
  }
  if (refusal) {
    if (batch != nullptr && !notification) {
      const std::lock_guard lock(batch->mutex);
      ++batch->remaining;
    }
    Deliver(connection, batch, notification, MakeError(id, *refusal));
    return;
  }
  work_cv_.notify_one();
  watchdog_cv_.notify_one();
}

void Server::Cancel(const Connection* connection, const Json& params) {
  const auto id = params.find("id");
  if (id == params.end()) return;
  std::shared_ptr<Job> queued;
  {
    const std::lock_guard lock(mutex_);
    for (const auto& [seq, job] : pending_) {
      if (job->connection.get() != connection || job->request.notification ||
          job->request.id != *id) {
        continue;
      }
      job->StopWith(StopReason::kCancelled);  // a running job's worker answers
      if (!job->running) {
        queued = job;
        queue_.erase(std::find(queue_.begin(), queue_.end(), job));
      }
      break;
    }
  }
  if (queued != nullptr) {
    Finish(queued, MakeError(queued->request.id, ReasonError(StopReason::kCancelled)));
  }
}

void Server::WorkerLoop() {
  for (;;) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock lock(mutex_);
      work_cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;
      job = queue_.front();
      queue_.pop_front();
      job->running = true;
    }
    const RequestContext context{.stop = &job->stop, .deadline = job->deadline};
    Json answer = Dispatch(methods_, job->request, context, options_.dispatch);
    const StopReason reason = job->reason.load();
    if (reason != StopReason::kNone) answer = MakeError(job->request.id, ReasonError(reason));
    Finish(job, answer);
  }
}

void Server::WatchdogLoop() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    const Clock::time_point now = Clock::now();
    Clock::time_point earliest = Clock::time_point::max();
    std::vector<std::shared_ptr<Job>> expired;
    for (const auto& [seq, job] : pending_) {
      if (job->reason.load() != StopReason::kNone) continue;
      if (job->deadline > now) {
        earliest = std::min(earliest, job->deadline);
      } else if (job->running) {
        job->StopWith(StopReason::kDeadline);  // its worker answers
      } else {
        job->StopWith(StopReason::kDeadline);
        expired.push_back(job);
        queue_.erase(std::find(queue_.begin(), queue_.end(), job));
      }
    }
    if (!expired.empty()) {
      lock.unlock();
      for (const auto& job : expired) {
        Finish(job, MakeError(job->request.id, ReasonError(StopReason::kDeadline)));
      }
      lock.lock();
      continue;
    }
    if (earliest == Clock::time_point::max()) {
      watchdog_cv_.wait(lock);
    } else {
      watchdog_cv_.wait_until(lock, earliest);
    }
  }
}

void Server::WaitIdle(const Connection* connection) {
  std::unique_lock lock(mutex_);
  idle_cv_.wait(lock, [&] {
    return std::none_of(pending_.begin(), pending_.end(),
                        [&](const auto& p) { return p.second->connection.get() == connection; });
  });
}

void Server::Disconnect(const Connection* connection) {
  std::vector<std::shared_ptr<Job>> dropped;  // released after the lock: they hold connections
  {
    const std::lock_guard lock(mutex_);
    for (auto it = pending_.begin(); it != pending_.end();) {
      const std::shared_ptr<Job>& job = it->second;
      if (job->connection.get() != connection) {
        ++it;
      } else if (job->running) {
        job->StopWith(StopReason::kDisconnected);  // its worker's answer goes nowhere
        ++it;
      } else {
        queue_.erase(std::find(queue_.begin(), queue_.end(), job));
        dropped.push_back(job);
        it = pending_.erase(it);
      }
    }
  }
  idle_cv_.notify_all();
}

void Server::OnShutdownRequest(std::function<void()> callback) {
  const std::lock_guard lock(mutex_);
  on_shutdown_ = std::move(callback);
}

void Server::Stop(double grace_s) {
  const std::lock_guard stop_lock(stop_mutex_);
  if (workers_.empty() && !watchdog_.joinable()) return;
  std::deque<std::shared_ptr<Job>> queued;
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
    queued.swap(queue_);
  }
  for (const auto& job : queued) {
    job->StopWith(StopReason::kShutdown);
    Finish(job, MakeError(job->request.id, ReasonError(StopReason::kShutdown)));
  }
  work_cv_.notify_all();
  watchdog_cv_.notify_all();
  {
    std::unique_lock lock(mutex_);
    idle_cv_.wait_for(lock, std::chrono::duration<double>(std::max(0.0, grace_s)),
                      [this] { return pending_.empty(); });
    for (const auto& [seq, job] : pending_) job->StopWith(StopReason::kShutdown);
  }
  for (std::thread& w : workers_) w.join();
  workers_.clear();
  watchdog_.join();
}

ServerStats Server::Stats() const {
  return {.lines = lines_.load(),
          .answers = answers_.load(),
          .busy = busy_.load(),
          .cancelled = cancelled_.load(),
          .expired = expired_.load()};
}

}  // namespace ctamp::service
