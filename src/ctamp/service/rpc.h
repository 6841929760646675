#pragma once

// JSON-RPC 2.0 messages (https://www.jsonrpc.org/specification) as `ctamp serve` reads and
// writes them: one JSON value per line. Parsing is bounded (the transport bounds the line's
// length, this parser its nesting depth), and every way a line can be wrong maps to one error
// object, so that the server answers each request exactly once and keeps serving.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ctamp::service {

/// Every message of the service: key order is kept, so that a result prints like `--json`.
using Json = nlohmann::ordered_json;

/// The error codes of the answers. -32768..-32000 are reserved by JSON-RPC 2.0; the
/// server-defined ones below -32000 follow its "server error" range, -32800 is the
/// Language Server Protocol's "request cancelled".
enum class ErrorCode : int {
  kParseError = -32700,      ///< the line is not JSON (or nested too deeply)
  kInvalidRequest = -32600,  ///< JSON, but not a request object (or the line is too long)
  kMethodNotFound = -32601,
  kInvalidParams = -32602,  ///< bad or unknown parameters, and every InputError (with `data`)
  kInternalError = -32603,
  kBusy = -32000,              ///< the queue is full: try again later
  kDeadlineExceeded = -32001,  ///< the request's deadline passed before it was answered
  kShuttingDown = -32002,      ///< the server stops and takes no more work
  kUnauthorized = -32003,      ///< the token is missing or wrong
  kCancelled = -32800,         ///< cancelled by `$/cancel`
};

/// An error answer. Thrown by method handlers (and caught only by the dispatcher) for what
/// the client got wrong; `data` is null or an object (file, line, field of an input error).
struct RpcError {
  ErrorCode code = ErrorCode::kInternalError;
  std::string message;
  Json data = nullptr;
};

/// One request or notification after envelope checks.
struct Request {
  /// The id as sent (string or number); null for a notification (no "id" member).
  Json id = nullptr;
  bool notification = false;
  std::string method;
  /// Always an object: missing params become {}. By-position params (an array) are refused.
  Json params = Json::object();
};

/// Limits of ParseLine.
struct ParseLimits {
  /// Deepest nesting of arrays and objects accepted; the request object itself is depth 1.
  int max_depth = 32;
};

/// What one line holds: requests (more than one for a batch) and, for whatever is not a
/// valid request, the error answer to send at once.
struct ParsedLine {
  std::vector<Request> requests;
  /// Error answers (whole response objects) for invalid elements, in order.
  std::vector<Json> errors;
  /// The line was a JSON array (a batch): the answers go back as one array.
  bool batch = false;
};

/// Parses one line. Never throws: a malformed line gives one -32700 answer with id null, a
/// non-request -32600 (with the id when one can be read), an empty batch one -32600.
ParsedLine ParseLine(std::string_view line, const ParseLimits& limits);

/// {"jsonrpc": "2.0", "id": id, "result": result}.
Json MakeResult(const Json& id, Json result);

/// {"jsonrpc": "2.0", "id": id, "error": {"code", "message"[, "data"]}}.
Json MakeError(const Json& id, const RpcError& error);

/// The answer's line: compact JSON without a newline; invalid UTF-8 (from a file name, say)
/// is replaced, never thrown on.
std::string Serialize(const Json& message);

}  // namespace ctamp::service
