#include "ctamp/service/rpc.h"

#include <utility>

namespace ctamp::service {
namespace {

struct TooDeep {};

bool IsValidId(const Json& id) { return id.is_string() || id.is_number() || id.is_null(); }

/// The error answer for an invalid request element, with its id when it has a usable one.
Json InvalidRequest(const Json& element, const std::string& what) {
  Json id = nullptr;
  if (element.is_object()) {
    const auto it = element.find("id");
    if (it != element.end() && IsValidId(*it)) id = *it;
  }
  return MakeError(id, {.code = ErrorCode::kInvalidRequest, .message = what});
}

/// Checks one element of a line (the whole line, or one entry of a batch).
void ParseElement(const Json& element, ParsedLine* out) {
  if (!element.is_object()) {
    out->errors.push_back(InvalidRequest(element, "a request must be a JSON object"));
    return;
  }
  const auto version = element.find("jsonrpc");
  if (version == element.end() || *version != "2.0") {
    out->errors.push_back(InvalidRequest(element, "\"jsonrpc\" must be \"2.0\""));
    return;
  }
  const auto method = element.find("method");
  if (method == element.end() || !method->is_string()) {
    out->errors.push_back(InvalidRequest(element, "\"method\" must be a string"));
    return;
  }
  Request request;
  const auto id = element.find("id");
  if (id == element.end()) {
    request.notification = true;
  } else if (!IsValidId(*id)) {
    out->errors.push_back(InvalidRequest(element, "\"id\" must be a string, a number or null"));
    return;
  } else {
    request.id = *id;
  }
  request.method = method->get<std::string>();
  const auto params = element.find("params");
  if (params != element.end()) {
    if (!params->is_object()) {
      // By-position parameters are valid JSON-RPC, but every method here takes named ones.
      const RpcError error{.code = ErrorCode::kInvalidParams,
                           .message = "\"params\" must be an object of named parameters"};
      if (!request.notification) out->errors.push_back(MakeError(request.id, error));
      return;
    }
    request.params = *params;
  }
  out->requests.push_back(std::move(request));
}

}  // namespace

ParsedLine ParseLine(std::string_view line, const ParseLimits& limits) {
  ParsedLine out;
  Json message;
  try {
    const Json::parser_callback_t depth_check = [&limits](int depth, Json::parse_event_t event,
                                                          Json&) {
      if ((event == Json::parse_event_t::object_start ||
           event == Json::parse_event_t::array_start) &&
          depth >= limits.max_depth) {
        throw TooDeep{};
      }
      return true;
    };
    message = Json::parse(line.begin(), line.end(), depth_check);
  } catch (const TooDeep&) {
    out.errors.push_back(MakeError(
        nullptr,
        {.code = ErrorCode::kParseError,
         .message = "nested deeper than " + std::to_string(limits.max_depth) + " levels"}));
    return out;
  } catch (const Json::exception&) {
    // nlohmann's message quotes the offending bytes; the answer does not echo the request.
    out.errors.push_back(
        MakeError(nullptr, {.code = ErrorCode::kParseError, .message = "the line is not JSON"}));
    return out;
  }
  if (message.is_array()) {
    out.batch = true;
    if (message.empty()) {
      out.errors.push_back(InvalidRequest(message, "an empty batch"));
      return out;
    }
    for (const Json& element : message) ParseElement(element, &out);
    return out;
  }
  ParseElement(message, &out);
  return out;
}

Json MakeResult(const Json& id, Json result) {
  return Json{{"jsonrpc", "2.0"}, {"id", id}, {"result", std::move(result)}};
}

Json MakeError(const Json& id, const RpcError& error) {
  Json e{{"code", static_cast<int>(error.code)}, {"message", error.message}};
  if (!error.data.is_null()) e["data"] = error.data;
  return Json{{"jsonrpc", "2.0"}, {"id", id}, {"error", std::move(e)}};
}

std::string Serialize(const Json& message) {
  return message.dump(-1, ' ', false, Json::error_handler_t::replace);
}

}  // namespace ctamp::service
