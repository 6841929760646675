#pragma once

// The methods of the service and the one place that turns their failures into error
// objects: a handler returns its result or throws (RpcError, InputError); Dispatch catches
// and answers, so that a bad request never ends the server.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "ctamp/service/rpc.h"

namespace ctamp::service {

/// What a handler gets besides its parameters.
struct RequestContext {
  /// Set when the request is cancelled, its deadline passes or the server stops; pass it to
  /// the work's options (SearchOptions::interrupt). Never null.
  const std::atomic<bool>* stop = nullptr;
  /// When the request must be answered.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};

/// A method: params (always an object) to result. Throws RpcError for bad parameters
/// (kInvalidParams), InputError for bad inputs; anything else is an internal error.
using Handler = std::function<Json(const Json& params, const RequestContext& context)>;

/// The methods by name.
using MethodTable = std::map<std::string, Handler, std::less<>>;

/// How Dispatch words input errors.
struct DispatchOptions {
  /// Remove quoted text from the message of an InputError whose file is a file on disk, so
  /// that an answer never repeats what a file holds (its path, line and field stay).
  bool redact_file_contents = true;
};

/// Runs `request` on its handler. Never throws: the answer is the result object or an error
/// object (-32601 unknown method; -32602 RpcError or InputError, the latter with
/// `data: {file, line, field}`; -32603 anything else). The id is the request's.
Json Dispatch(const MethodTable& methods, const Request& request, const RequestContext& context,
              const DispatchOptions& options = {});

/// The -32602 error of an input error: message `file:line: field: what`, data {file, line,
/// field}. When `redact` and the file exists on disk, quoted text is removed from `what` and
/// every part of the field that is not a word of the input formats (an unknown key, an
/// object's name) becomes "...": nothing the file holds is repeated.
RpcError InputErrorToRpc(const std::string& what, const std::string& file, int line,
                         const std::string& field, bool redact);

/// `text` with the contents of every '...' and "..." span replaced by "...".
std::string RedactQuoted(const std::string& text);

/// Reads an optional parameter, or throws RpcError(kInvalidParams) naming it when its type
/// is wrong. Helpers for handlers.
std::string StringParam(const Json& params, std::string_view name, const std::string& fallback);
double NumberParam(const Json& params, std::string_view name, double fallback);
bool BoolParam(const Json& params, std::string_view name, bool fallback);
/// A non-negative integer (seeds, counts) up to `max`.
std::uint64_t UnsignedParam(const Json& params, std::string_view name, std::uint64_t fallback,
                            std::uint64_t max);
/// A string or an array of strings (repeatable options such as `object`).
std::vector<std::string> StringListParam(const Json& params, std::string_view name);
/// Throws RpcError(kInvalidParams) naming the first key of `params` not in `known`.
void RequireKnownParams(const Json& params, std::initializer_list<std::string_view> known);

}  // namespace ctamp::service
