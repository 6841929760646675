#include "ctamp/service/rpc.h"

#include <gtest/gtest.h>

#include <string>

namespace ctamp::service {
namespace {

int ErrorCodeOf(const Json& answer) { return answer.at("error").at("code").get<int>(); }

TEST(RpcTest, ReadsARequestWithNamedParams) {
  const ParsedLine p = ParseLine(
      R"({"jsonrpc": "2.0", "id": 7, "method": "filter", "params": {"scene": "stacking"}})", {});
  ASSERT_EQ(p.requests.size(), 1u);
  EXPECT_TRUE(p.errors.empty());
  EXPECT_FALSE(p.batch);
  EXPECT_EQ(p.requests[0].id, 7);
  EXPECT_FALSE(p.requests[0].notification);
  EXPECT_EQ(p.requests[0].method, "filter");
  EXPECT_EQ(p.requests[0].params.at("scene"), "stacking");
}

TEST(RpcTest, AMissingIdMakesANotificationAndMissingParamsAnEmptyObject) {
  const ParsedLine p = ParseLine(R"({"jsonrpc": "2.0", "method": "$/cancel"})", {});
  ASSERT_EQ(p.requests.size(), 1u);
  EXPECT_TRUE(p.requests[0].notification);
  EXPECT_TRUE(p.requests[0].params.is_object());
  EXPECT_TRUE(p.requests[0].params.empty());
}

TEST(RpcTest, MalformedJsonIsAParseErrorWithNullIdThatDoesNotEchoTheLine) {
  const ParsedLine p = ParseLine(R"({"jsonrpc": "2.0", "id": 1, "method": "SECRET)", {});
  ASSERT_EQ(p.errors.size(), 1u);
  EXPECT_TRUE(p.requests.empty());
  EXPECT_EQ(ErrorCodeOf(p.errors[0]), -32700);
  EXPECT_TRUE(p.errors[0].at("id").is_null());
  EXPECT_EQ(Serialize(p.errors[0]).find("SECRET"), std::string::npos);
}

TEST(RpcTest, NestingDeeperThanTheLimitIsAParseError) {
  std::string deep = R"({"jsonrpc": "2.0", "id": 1, "method": "m", "params": {"a": )";
  for (int i = 0; i < 40; ++i) deep += "[";
  for (int i = 0; i < 40; ++i) deep += "]";
  deep += "}}";
  const ParsedLine p = ParseLine(deep, {.max_depth = 32});
  ASSERT_EQ(p.errors.size(), 1u);
  EXPECT_EQ(ErrorCodeOf(p.errors[0]), -32700);
  // Within the limit it is a request.
  EXPECT_EQ(ParseLine(deep, {.max_depth = 64}).requests.size(), 1u);
}

TEST(RpcTest, NonRequestsAreInvalidRequestsKeepingAReadableId) {
  for (const char* line :
       {R"([1])", R"({"id": 3, "method": "m"})", R"({"jsonrpc": "1.0", "id": 3, "method": "m"})",
        R"({"jsonrpc": "2.0", "id": 3, "method": 5})", R"("text")"}) {
    const ParsedLine p = ParseLine(line, {});
    ASSERT_EQ(p.errors.size(), 1u) << line;
    EXPECT_EQ(ErrorCodeOf(p.errors[0]), -32600) << line;
  }
  EXPECT_EQ(ParseLine(R"({"id": 3, "method": "m"})", {}).errors[0].at("id"), 3);
  const ParsedLine bad_id = ParseLine(R"({"jsonrpc": "2.0", "id": [1], "method": "m"})", {});
  ASSERT_EQ(bad_id.errors.size(), 1u);
  EXPECT_TRUE(bad_id.errors[0].at("id").is_null());
}

TEST(RpcTest, PositionalParamsAreInvalidParams) {
  const ParsedLine p =
      ParseLine(R"({"jsonrpc": "2.0", "id": "a", "method": "m", "params": [1]})", {});
  ASSERT_EQ(p.errors.size(), 1u);
  EXPECT_EQ(ErrorCodeOf(p.errors[0]), -32602);
  EXPECT_EQ(p.errors[0].at("id"), "a");
}

TEST(RpcTest, ABatchGivesItsRequestsAndAnErrorPerBadElement) {
  const ParsedLine p = ParseLine(
      R"([{"jsonrpc": "2.0", "id": 1, "method": "a"}, 5, {"jsonrpc": "2.0", "method": "b"}])", {});
  EXPECT_TRUE(p.batch);
  ASSERT_EQ(p.requests.size(), 2u);
  EXPECT_EQ(p.requests[0].method, "a");
  EXPECT_TRUE(p.requests[1].notification);
  ASSERT_EQ(p.errors.size(), 1u);
  EXPECT_EQ(ErrorCodeOf(p.errors[0]), -32600);
  const ParsedLine empty = ParseLine("[]", {});
  ASSERT_EQ(empty.errors.size(), 1u);
  EXPECT_EQ(ErrorCodeOf(empty.errors[0]), -32600);
}

TEST(RpcTest, AnswersHaveTheJsonRpcShape) {
  const Json ok = MakeResult(4, Json{{"consistent", true}});
  EXPECT_EQ(ok.at("jsonrpc"), "2.0");
  EXPECT_EQ(ok.at("id"), 4);
  EXPECT_EQ(ok.at("result").at("consistent"), true);
  const Json error = MakeError(
      "x", {.code = ErrorCode::kInvalidParams, .message = "m", .data = Json{{"field", "scene"}}});
  EXPECT_EQ(error.at("error").at("code"), -32602);
  EXPECT_EQ(error.at("error").at("data").at("field"), "scene");
  EXPECT_FALSE(
      MakeError(1, {.code = ErrorCode::kBusy, .message = "b"}).at("error").contains("data"));
}

TEST(RpcTest, SerializeReplacesInvalidUtf8InsteadOfThrowing) {
  const std::string line = Serialize(MakeResult(1, std::string("\xff\xfe")));
  EXPECT_EQ(line.find('\n'), std::string::npos);
  EXPECT_NE(line.find("result"), std::string::npos);
}

}  // namespace
}  // namespace ctamp::service
