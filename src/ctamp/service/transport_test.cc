#include "ctamp/service/transport.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <condition_variable>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>

#include "ctamp/common/error.h"

namespace ctamp::service {
namespace {

namespace fs = std::filesystem;

struct Pipe {
  int fds[2] = {-1, -1};
  Pipe() { EXPECT_EQ(::pipe(fds), 0); }
  ~Pipe() {
    CloseWrite();
    if (fds[0] >= 0) ::close(fds[0]);
  }
  void Write(const std::string& s) {
    ASSERT_EQ(::write(fds[1], s.data(), s.size()), static_cast<ssize_t>(s.size()));
  }
  void CloseWrite() {
    if (fds[1] >= 0) ::close(fds[1]);
    fds[1] = -1;
  }
};

TEST(LineReaderTest, ReadsLinesDropsCarriageReturnsAndReturnsALastLineWithoutNewline) {
  Pipe in;
  WakePipe wake;
  in.Write("one\r\ntwo\nthree");
  in.CloseWrite();
  LineReader reader(in.fds[0], wake.fd(), 100);
  std::string line;
  ASSERT_EQ(reader.Next(&line), LineReader::Event::kLine);
  EXPECT_EQ(line, "one");
  ASSERT_EQ(reader.Next(&line), LineReader::Event::kLine);
  EXPECT_EQ(line, "two");
  ASSERT_EQ(reader.Next(&line), LineReader::Event::kLine);
  EXPECT_EQ(line, "three");
  EXPECT_EQ(reader.Next(&line), LineReader::Event::kEnd);
}

TEST(LineReaderTest, SkipsAnOversizedLineAndReadsTheNext) {
  Pipe in;
  WakePipe wake;
  std::thread writer([&] {
    in.Write(std::string(10, 'a') + "\n");            // exactly the limit: a line
    in.Write(std::string(300000, 'b') + "\nnext\n");  // far over it, in many reads
    in.Write(std::string(11, 'c'));                   // over it at the end of input
    in.CloseWrite();
  });
  LineReader reader(in.fds[0], wake.fd(), 10);
  std::string line;
  ASSERT_EQ(reader.Next(&line), LineReader::Event::kLine);
  EXPECT_EQ(line, std::string(10, 'a'));
  EXPECT_EQ(reader.Next(&line), LineReader::Event::kOversized);
  ASSERT_EQ(reader.Next(&line), LineReader::Event::kLine);
  EXPECT_EQ(line, "next");
  EXPECT_EQ(reader.Next(&line), LineReader::Event::kOversized);
  EXPECT_EQ(reader.Next(&line), LineReader::Event::kEnd);
  writer.join();
}

TEST(LineReaderTest, AWakeEndsAWaitingRead) {
  Pipe in;
  WakePipe wake;
  LineReader reader(in.fds[0], wake.fd(), 10);
  std::thread waker([&] { wake.Wake(); });
  std::string line;
  EXPECT_EQ(reader.Next(&line), LineReader::Event::kWoken);
  waker.join();
  EXPECT_TRUE(wake.woken());
}

TEST(ListenAddressTest, ParsesLoopbackOtherAddressesAndUnixSockets) {
  const ListenAddress v4 = ParseListenAddress("127.0.0.1:8080");
  EXPECT_EQ(v4.kind, ListenAddress::Kind::kTcp);
  EXPECT_EQ(v4.host, "127.0.0.1");
  EXPECT_EQ(v4.port, 8080);
  EXPECT_TRUE(v4.local);
  EXPECT_TRUE(ParseListenAddress("[::1]:0").local);
  EXPECT_TRUE(ParseListenAddress("localhost:1").local);
  EXPECT_TRUE(ParseListenAddress("127.9.9.9:1").local);
  EXPECT_FALSE(ParseListenAddress("0.0.0.0:8080").local);
  EXPECT_FALSE(ParseListenAddress("192.168.1.2:8080").local);
  EXPECT_FALSE(ParseListenAddress("[::]:8080").local);
  const ListenAddress u = ParseListenAddress("unix:/tmp/ctamp.sock");
  EXPECT_EQ(u.kind, ListenAddress::Kind::kUnix);
  EXPECT_EQ(u.path, "/tmp/ctamp.sock");
  EXPECT_EQ(ParseListenAddress("./ctamp.sock").kind, ListenAddress::Kind::kUnix);
  for (const char* bad :
       {"8080", "example.org:80", "127.0.0.1:99999", "127.0.0.1:x", "[::1]8080", "unix:"}) {
    EXPECT_THROW(ParseListenAddress(bad), InputError) << bad;
  }
}

MethodTable EchoMethods() {
  MethodTable m;
  m["echo"] = [](const Json& params, const RequestContext&) { return params; };
  return m;
}

/// A blocking client of a listening socket.
class Client {
 public:
  explicit Client(int fd) : fd_(fd) {}
  ~Client() { ::close(fd_); }
  void Send(const std::string& line) {
    const std::string out = line + "\n";
    ASSERT_EQ(::send(fd_, out.data(), out.size(), MSG_NOSIGNAL), static_cast<ssize_t>(out.size()));
  }
  /// The next line; empty at the end of the connection.
  std::string Receive() {
    for (;;) {
      const auto newline = buffer_.find('\n');
      if (newline != std::string::npos) {
        std::string line = buffer_.substr(0, newline);
        buffer_.erase(0, newline + 1);
        return line;
      }
      char chunk[4096];
      const ssize_t n = ::recv(fd_, chunk, sizeof(chunk), 0);
      if (n <= 0) return {};
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }

 private:
  int fd_;
  std::string buffer_;
};

int ConnectTcp(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)), 0);
  return fd;
}

int ConnectUnix(const fs::path& path) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::strncpy(a.sun_path, path.c_str(), sizeof(a.sun_path) - 1);
  EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)), 0);
  return fd;
}

/// Runs ServeListener on a thread and reports the address it listens on.
class ListenerThread {
 public:
  ListenerThread(Server* server, WakePipe* wake, const std::string& address,
                 TransportOptions options = {}) {
    options.on_listening = [this](const std::string& where) {
      {
        const std::lock_guard lock(mutex_);
        where_ = where;
      }
      cv_.notify_all();
    };
    thread_ = std::thread([=, this] {
      try {
        ServeListener(*server, *wake, ParseListenAddress(address), options);
      } catch (const InputError& e) {
        const std::lock_guard lock(mutex_);
        where_ = std::string("error: ") + e.what();
      }
      cv_.notify_all();
    });
  }
  ~ListenerThread() { thread_.join(); }
  std::string Where() {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, std::chrono::seconds(60), [this] { return !where_.empty(); });
    return where_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::string where_;
  std::thread thread_;
};

TEST(ServeListenerTest, ServesTcpClientsOnLoopbackAndStopsOnAShutdownRequest) {
  Server server(EchoMethods(), {.workers = 2});
  WakePipe wake;
  ListenerThread listener(&server, &wake, "127.0.0.1:0", {.max_request_bytes = 1000});
  const std::string where = listener.Where();
  ASSERT_EQ(where.rfind("127.0.0.1:", 0), 0u) << where;
  const int port = std::stoi(where.substr(where.find(':') + 1));
  Client a(ConnectTcp(port));
  Client b(ConnectTcp(port));
  a.Send(R"({"jsonrpc": "2.0", "id": 1, "method": "echo", "params": {"from": "a"}})");
  b.Send(R"({"jsonrpc": "2.0", "id": 1, "method": "echo", "params": {"from": "b"}})");
  EXPECT_EQ(Json::parse(a.Receive()).at("result").at("from"), "a");
  EXPECT_EQ(Json::parse(b.Receive()).at("result").at("from"), "b");
  a.Send(std::string(5000, 'x'));  // oversized
  EXPECT_EQ(Json::parse(a.Receive()).at("error").at("code"), -32600);
  a.Send(R"({"jsonrpc": "2.0", "id": 2, "method": "shutdown"})");
  EXPECT_EQ(Json::parse(a.Receive()).at("result"), Json::object());
  EXPECT_EQ(a.Receive(), "");  // closed by the server
  EXPECT_EQ(b.Receive(), "");
}

TEST(ServeListenerTest, AUnixSocketIsOwnerOnlyAndRemovedWhenWoken) {
  const fs::path path =
      fs::temp_directory_path() / ("ctamp_transport_" + std::to_string(::getpid()) + ".sock");
  Server server(EchoMethods(), {.workers = 1});
  WakePipe wake;
  {
    ListenerThread listener(&server, &wake, "unix:" + path.string());
    ASSERT_EQ(listener.Where(), "unix:" + path.string());
    struct stat st {};
    ASSERT_EQ(::stat(path.c_str(), &st), 0);
    EXPECT_TRUE(S_ISSOCK(st.st_mode));
    EXPECT_EQ(st.st_mode & 0777, 0600u);
    Client c(ConnectUnix(path));
    c.Send(R"({"jsonrpc": "2.0", "id": "u", "method": "echo", "params": {"k": 1}})");
    EXPECT_EQ(Json::parse(c.Receive()).at("id"), "u");
    wake.Wake();
    EXPECT_EQ(c.Receive(), "");
  }
  EXPECT_FALSE(fs::exists(fs::symlink_status(path)));
}

TEST(ServeListenerTest, RefusesToReplaceAFileThatIsNotASocket) {
  const fs::path path =
      fs::temp_directory_path() / ("ctamp_transport_file_" + std::to_string(::getpid()));
  { std::ofstream(path) << "keep me\n"; }
  Server server(EchoMethods(), {.workers = 1});
  WakePipe wake;
  {
    ListenerThread listener(&server, &wake, path.string());
    EXPECT_EQ(listener.Where().rfind("error: --listen", 0), 0u);
  }
  EXPECT_TRUE(fs::is_regular_file(path));
  fs::remove(path);
}

TEST(ServeListenerTest, AClientBeyondTheLimitIsAnsweredBusyAndClosed) {
  Server server(EchoMethods(), {.workers = 1});
  WakePipe wake;
  ListenerThread listener(&server, &wake, "127.0.0.1:0", {.max_clients = 1});
  const std::string where = listener.Where();
  const int port = std::stoi(where.substr(where.find(':') + 1));
  Client first(ConnectTcp(port));
  first.Send(R"({"jsonrpc": "2.0", "id": 1, "method": "echo"})");
  EXPECT_FALSE(first.Receive().empty());  // accepted and served
  Client second(ConnectTcp(port));
  EXPECT_EQ(Json::parse(second.Receive()).at("error").at("code"), -32000);
  EXPECT_EQ(second.Receive(), "");
  wake.Wake();
}

TEST(ServeStdioTest, AnswersEveryRequestBeforeEndingAtTheEndOfInput) {
  Pipe in;
  Pipe out;
  Server server(EchoMethods(), {.workers = 2});
  WakePipe wake;
  for (int i = 0; i < 50; ++i) {
    in.Write(R"({"jsonrpc": "2.0", "id": )" + std::to_string(i) + R"(, "method": "echo"})" + "\n");
  }
  in.Write("\n   \n");  // blank lines are skipped, not answered
  in.CloseWrite();
  ServeStdio(server, wake, {}, in.fds[0], out.fds[1]);
  out.CloseWrite();
  std::string all;
  char chunk[4096];
  for (ssize_t n; (n = ::read(out.fds[0], chunk, sizeof(chunk))) > 0;) all.append(chunk, n);
  int lines = 0;
  for (char c : all) lines += c == '\n' ? 1 : 0;
  EXPECT_EQ(lines, 50);
}

}  // namespace
}  // namespace ctamp::service
