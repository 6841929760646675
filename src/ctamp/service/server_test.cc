#include "ctamp/service/server.h"

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "ctamp/common/error.h"

namespace ctamp::service {
namespace {

using namespace std::chrono_literals;

/// Collects the answer lines of one client.
class FakeConnection : public Connection {
 public:
  void Send(const std::string& line) override {
    {
      const std::lock_guard lock(mutex_);
      lines_.push_back(Json::parse(line));
    }
    cv_.notify_all();
  }
  /// Waits (a hang guard, not a timing check) for at least `n` lines and returns them.
  std::vector<Json> WaitFor(std::size_t n) {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, 60s, [&] { return lines_.size() >= n; });
    return lines_;
  }
  /// The answer with id `id`; fails the test when there is none.
  Json AnswerTo(const Json& id, std::size_t expected_lines) {
    for (const Json& line : WaitFor(expected_lines)) {
      if (line.is_object() && line.at("id") == id) return line;
    }
    ADD_FAILURE() << "no answer to " << id.dump();
    return Json::object();
  }
  std::size_t size() {
    const std::lock_guard lock(mutex_);
    return lines_.size();
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<Json> lines_;
};

/// A latch the "hold" method waits on.
struct Gate {
  std::mutex mutex;
  std::condition_variable cv;
  bool open = false;
  int entered = 0;
  void Open() {
    {
      const std::lock_guard lock(mutex);
      open = true;
    }
    cv.notify_all();
  }
  int Entered() {
    const std::lock_guard lock(mutex);
    return entered;
  }
  void WaitEntered(int n) {
    std::unique_lock lock(mutex);
    cv.wait_for(lock, 60s, [&] { return entered >= n; });
  }
};

/// Fake methods: echo (params), hold (until the gate opens or the request is stopped),
/// input_error, crash.
MethodTable FakeMethods(Gate* gate) {
  MethodTable m;
  m["echo"] = [](const Json& params, const RequestContext&) { return params; };
  m["hold"] = [gate](const Json&, const RequestContext& context) {
    std::unique_lock lock(gate->mutex);
    ++gate->entered;
    gate->cv.notify_all();
    while (!gate->open && !context.stop->load()) gate->cv.wait_for(lock, 1ms);
    return Json{{"stopped", context.stop->load()}};
  };
  m["input_error"] = [](const Json& params, const RequestContext&) -> Json {
    throw InputError(params.value("file", std::string("scene.yaml")), 12, "objects.cup1",
                     "unknown key 'SECRET_WORD'");
  };
  m["crash"] = [](const Json&, const RequestContext&) -> Json { throw std::runtime_error("boom"); };
  return m;
}

std::string Call(const Json& id, const std::string& method, const Json& params = Json::object()) {
  return Serialize(Json{{"jsonrpc", "2.0"}, {"id", id}, {"method", method}, {"params", params}});
}

int CodeOf(const Json& answer) { return answer.at("error").at("code").get<int>(); }

TEST(ServerTest, AnswersEveryRequestOfManyClientsExactlyOnce) {
  Gate gate;
  Server server(FakeMethods(&gate), {.workers = 3, .queue_capacity = 10000});
  constexpr int kClients = 4;
  constexpr int kPerClient = 200;
  std::vector<std::shared_ptr<FakeConnection>> clients;
  std::vector<std::thread> threads;
  for (int c = 0; c < kClients; ++c) {
    clients.push_back(std::make_shared<FakeConnection>());
    threads.emplace_back([&server, client = clients.back()] {
      for (int i = 0; i < kPerClient; ++i) server.HandleLine(client, Call(i, "echo", {{"i", i}}));
    });
  }
  for (std::thread& t : threads) t.join();
  for (const auto& client : clients) {
    const std::vector<Json> lines = client->WaitFor(kPerClient);
    ASSERT_EQ(lines.size(), static_cast<std::size_t>(kPerClient));
    std::set<int> ids;
    for (const Json& line : lines) {
      EXPECT_EQ(line.at("result").at("i"), line.at("id"));
      ids.insert(line.at("id").get<int>());
    }
    EXPECT_EQ(ids.size(), static_cast<std::size_t>(kPerClient));
  }
  EXPECT_EQ(server.Stats().answers, static_cast<std::uint64_t>(kClients * kPerClient));
}

TEST(ServerTest, AFullQueueAnswersBusyAndTheServerKeepsServing) {
  Gate gate;
  Server server(FakeMethods(&gate), {.workers = 1, .queue_capacity = 1});
  auto client = std::make_shared<FakeConnection>();
  server.HandleLine(client, Call(1, "hold"));
  gate.WaitEntered(1);
  server.HandleLine(client, Call(2, "hold"));  // queued
  server.HandleLine(client, Call(3, "hold"));  // no room
  EXPECT_EQ(CodeOf(client->AnswerTo(3, 1)), -32000);
  gate.Open();
  EXPECT_EQ(client->AnswerTo(1, 3).at("result").at("stopped"), false);
  EXPECT_EQ(client->AnswerTo(2, 3).at("result").at("stopped"), false);
  EXPECT_EQ(server.Stats().busy, 1u);
}

TEST(ServerTest, CancelStopsARunningRequestAndAnswersItCancelled) {
  Gate gate;
  Server server(FakeMethods(&gate), {.workers = 1});
  auto client = std::make_shared<FakeConnection>();
  server.HandleLine(client, Call("a", "hold"));
  gate.WaitEntered(1);
  server.HandleLine(client, R"({"jsonrpc": "2.0", "method": "$/cancel", "params": {"id": "a"}})");
  EXPECT_EQ(CodeOf(client->AnswerTo("a", 1)), -32800);
  EXPECT_EQ(client->WaitFor(1).size(), 1u);  // the notification got no answer
}

TEST(ServerTest, CancelAnswersAQueuedRequestWithoutRunningIt) {
  Gate gate;
  Server server(FakeMethods(&gate), {.workers = 1});
  auto client = std::make_shared<FakeConnection>();
  auto other = std::make_shared<FakeConnection>();
  server.HandleLine(client, Call(1, "hold"));
  gate.WaitEntered(1);
  server.HandleLine(client, Call(2, "hold"));
  // Another client's cancel of the same id does not touch it.
  server.HandleLine(other, Call(9, "$/cancel", {{"id", 2}}));
  EXPECT_TRUE(other->AnswerTo(9, 1).at("result").is_null());
  server.HandleLine(client, Call(3, "$/cancel", {{"id", 2}}));
  EXPECT_EQ(CodeOf(client->AnswerTo(2, 2)), -32800);
  gate.Open();
  EXPECT_EQ(client->AnswerTo(1, 3).at("result").at("stopped"), false);
  EXPECT_EQ(gate.Entered(), 1);  // request 2 never ran
}

TEST(ServerTest, APassedDeadlineStopsARunningRequest) {
  Gate gate;
  Server server(FakeMethods(&gate), {.workers = 1});
  auto client = std::make_shared<FakeConnection>();
  server.HandleLine(client, Call(1, "hold", {{"deadline", 0.05}}));
  EXPECT_EQ(CodeOf(client->AnswerTo(1, 1)), -32001);
  EXPECT_EQ(server.Stats().expired, 1u);
}

TEST(ServerTest, APassedDeadlineAnswersAQueuedRequest) {
  Gate gate;
  Server server(FakeMethods(&gate), {.workers = 1});
  auto client = std::make_shared<FakeConnection>();
  server.HandleLine(client, Call(1, "hold"));
  gate.WaitEntered(1);
  server.HandleLine(client, Call(2, "hold", {{"deadline", 0.05}}));
  EXPECT_EQ(CodeOf(client->AnswerTo(2, 1)), -32001);
  gate.Open();
  EXPECT_EQ(client->AnswerTo(1, 2).at("result").at("stopped"), false);
  EXPECT_EQ(gate.Entered(), 1);
}

TEST(ServerTest, ABadDeadlineIsInvalidParams) {
  Gate gate;
  Server server(FakeMethods(&gate), {});
  auto client = std::make_shared<FakeConnection>();
  server.HandleLine(client, Call(1, "echo", {{"deadline", -1}}));
  server.HandleLine(client, Call(2, "echo", {{"deadline", "soon"}}));
  EXPECT_EQ(CodeOf(client->AnswerTo(1, 2)), -32602);
  EXPECT_EQ(CodeOf(client->AnswerTo(2, 2)), -32602);
}

TEST(ServerTest, UnknownMethodsMalformedLinesAndCrashesGetErrorsAndTheServerKeepsServing) {
  Gate gate;
  Server server(FakeMethods(&gate), {});
  auto client = std::make_shared<FakeConnection>();
  server.HandleLine(client, Call(1, "nope"));
  server.HandleLine(client, "{not json");
  server.HandleLine(client, Call(2, "crash"));
  server.HandleOversized(client, 100);
  server.HandleLine(client, Call(3, "echo", {{"ok", true}}));
  EXPECT_EQ(CodeOf(client->AnswerTo(1, 5)), -32601);
  EXPECT_EQ(CodeOf(client->AnswerTo(2, 5)), -32603);
  EXPECT_EQ(client->AnswerTo(3, 5).at("result").at("ok"), true);
  int null_ids = 0;
  for (const Json& line : client->WaitFor(5)) null_ids += line.at("id").is_null() ? 1 : 0;
  EXPECT_EQ(null_ids, 2);  // the parse error and the oversized line
}

TEST(ServerTest, AnInputErrorIsInvalidParamsWithFileLineAndField) {
  Gate gate;
  Server server(FakeMethods(&gate), {});
  auto client = std::make_shared<FakeConnection>();
  server.HandleLine(client, Call(1, "input_error", {{"file", "<scene_yaml>"}}));
  const Json error = client->AnswerTo(1, 1).at("error");
  EXPECT_EQ(error.at("code"), -32602);
  EXPECT_EQ(error.at("data").at("file"), "<scene_yaml>");
  EXPECT_EQ(error.at("data").at("line"), 12);
  EXPECT_EQ(error.at("data").at("field"), "objects.cup1");
  // Not a file on disk: the text came from the request and is kept.
  EXPECT_NE(error.at("message").get<std::string>().find("SECRET_WORD"), std::string::npos);
}

TEST(ServerTest, AnInputErrorOfAFileOnDiskDoesNotRepeatWhatTheFileHolds) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("server_test_" + std::to_string(::getpid()));
  std::ofstream(file) << "SECRET_WORD: 1\n";
  Gate gate;
  Server server(FakeMethods(&gate), {});
  auto client = std::make_shared<FakeConnection>();
  server.HandleLine(client, Call(1, "input_error", {{"file", file.string()}}));
  const Json error = client->AnswerTo(1, 1).at("error");
  std::filesystem::remove(file);
  const std::string message = error.at("message").get<std::string>();
  EXPECT_EQ(message.find("SECRET_WORD"), std::string::npos) << message;
  EXPECT_EQ(message.rfind(file.string() + ":12: objects....: unknown key", 0), 0u) << message;
  EXPECT_EQ(error.at("data").at("field"), "objects....");
  EXPECT_EQ(error.at("data").at("line"), 12);
}

TEST(ServerTest, WithATokenOnlyRequestsCarryingItAreServed) {
  Gate gate;
  Server server(FakeMethods(&gate), {.token = "0123456789abcdef"});
  auto client = std::make_shared<FakeConnection>();
  server.HandleLine(client, Call(1, "echo", {{"x", 1}}));
  server.HandleLine(client, Call(2, "echo", {{"x", 2}, {"token", "0123456789abcdeX"}}));
  server.HandleLine(client, Call(3, "echo", {{"x", 3}, {"token", "0123456789abcdef"}}));
  server.HandleLine(client, Call(4, "shutdown", {{"token", "wrong"}}));
  EXPECT_EQ(CodeOf(client->AnswerTo(1, 4)), -32003);
  EXPECT_EQ(CodeOf(client->AnswerTo(2, 4)), -32003);
  EXPECT_EQ(CodeOf(client->AnswerTo(4, 4)), -32003);
  // The token is not handed to the method.
  EXPECT_EQ(client->AnswerTo(3, 4).at("result"), (Json{{"x", 3}}));
}

TEST(ServerTest, ShutdownIsAnsweredThenReported) {
  Gate gate;
  Server server(FakeMethods(&gate), {});
  auto client = std::make_shared<FakeConnection>();
  std::size_t answers_before_callback = 0;
  int calls = 0;
  server.OnShutdownRequest([&] {
    answers_before_callback = client->size();
    ++calls;
  });
  server.HandleLine(client, Call(1, "shutdown"));
  server.HandleLine(client, Call(2, "shutdown"));
  EXPECT_EQ(client->AnswerTo(1, 2).at("result"), Json::object());
  EXPECT_EQ(answers_before_callback, 1u);
  EXPECT_EQ(calls, 1);
}

TEST(ServerTest, StopAnswersQueuedAndLateRequestsShuttingDown) {
  Gate gate;
  Server server(FakeMethods(&gate), {.workers = 1});
  auto client = std::make_shared<FakeConnection>();
  server.HandleLine(client, Call(1, "hold"));
  gate.WaitEntered(1);
  server.HandleLine(client, Call(2, "echo"));
  server.Stop(0);  // no grace: the running request is stopped
  server.HandleLine(client, Call(3, "echo"));
  EXPECT_EQ(CodeOf(client->AnswerTo(1, 3)), -32002);
  EXPECT_EQ(CodeOf(client->AnswerTo(2, 3)), -32002);
  EXPECT_EQ(CodeOf(client->AnswerTo(3, 3)), -32002);
}

TEST(ServerTest, ABatchIsAnsweredAsOneArrayWithoutItsNotifications) {
  Gate gate;
  Server server(FakeMethods(&gate), {});
  auto client = std::make_shared<FakeConnection>();
  server.HandleLine(client, R"([{"jsonrpc": "2.0", "id": 1, "method": "echo", "params": {"a": 1}},
      {"jsonrpc": "2.0", "method": "echo"}, 7, {"jsonrpc": "2.0", "id": 2, "method": "nope"}])");
  const std::vector<Json> lines = client->WaitFor(1);
  ASSERT_EQ(lines.size(), 1u);
  ASSERT_TRUE(lines[0].is_array());
  ASSERT_EQ(lines[0].size(), 3u);
  std::map<std::string, Json> by_id;
  for (const Json& a : lines[0]) by_id[a.at("id").dump()] = a;
  EXPECT_EQ(by_id.at("1").at("result").at("a"), 1);
  EXPECT_EQ(CodeOf(by_id.at("2")), -32601);
  EXPECT_EQ(CodeOf(by_id.at("null")), -32600);
  // A batch of notifications only gets no answer at all.
  server.HandleLine(client, R"([{"jsonrpc": "2.0", "method": "echo"}])");
  server.HandleLine(client, Call(3, "echo"));
  client->AnswerTo(3, 2);
  EXPECT_EQ(client->size(), 2u);
}

TEST(ServerTest, AnIdInUseByAnUnansweredRequestIsRefused) {
  Gate gate;
  Server server(FakeMethods(&gate), {.workers = 1});
  auto client = std::make_shared<FakeConnection>();
  server.HandleLine(client, Call(1, "hold"));
  gate.WaitEntered(1);
  server.HandleLine(client, Call(1, "echo"));
  const std::vector<Json> first = client->WaitFor(1);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(CodeOf(first[0]), -32600);
  gate.Open();
  EXPECT_EQ(client->WaitFor(2).size(), 2u);
}

TEST(ServerTest, DisconnectStopsTheClientsRequestsAndDropsTheirAnswers) {
  Gate gate;
  Server server(FakeMethods(&gate), {.workers = 1});
  auto client = std::make_shared<FakeConnection>();
  server.HandleLine(client, Call(1, "hold"));
  gate.WaitEntered(1);
  server.HandleLine(client, Call(2, "hold"));
  server.Disconnect(client.get());
  server.WaitIdle(client.get());
  EXPECT_EQ(gate.Entered(), 1);  // the queued one never ran
  EXPECT_EQ(client->size(), 0u);
  auto other = std::make_shared<FakeConnection>();
  server.HandleLine(other, Call(1, "echo"));
  EXPECT_TRUE(other->AnswerTo(1, 1).contains("result"));
}

TEST(ServerTest, InvalidOptionsAreInputErrors) {
  Gate gate;
  EXPECT_THROW(Server(FakeMethods(&gate), {.queue_capacity = 0}), InputError);
  EXPECT_THROW(Server(FakeMethods(&gate), {.deadline_s = 0}), InputError);
  EXPECT_THROW(Server(FakeMethods(&gate), {.workers = -1}), InputError);
}

}  // namespace
}  // namespace ctamp::service
