#include "ctamp/service/dispatcher.h"

#include <cmath>
#include <filesystem>
#include <new>
#include <system_error>

#include "ctamp/common/error.h"
#include "ctamp/common/interrupt.h"

namespace ctamp::service {
namespace {

RpcError BadParam(std::string_view name, const std::string& what) {
  return {.code = ErrorCode::kInvalidParams,
          .message = std::string(name) + ": " + what,
          .data = Json{{"field", std::string(name)}}};
}

const Json* Find(const Json& params, std::string_view name) {
  const auto it = params.find(std::string(name));
  return it == params.end() ? nullptr : &*it;
}

bool IsFileOnDisk(const std::string& file) {
  std::error_code ec;
  return !file.empty() && std::filesystem::is_regular_file(file, ec);
}

}  // namespace

std::string RedactQuoted(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  char open = 0;
  for (const char c : text) {
    if (open == 0) {
      out += c;
      if (c == '\'' || c == '"') open = c;
    } else if (c == open) {
      out += "...";
      out += c;
      open = 0;
    }
  }
  if (open != 0) out += "...";
  return out;
}

RpcError InputErrorToRpc(const std::string& what, const std::string& file, int line,
                         const std::string& field, bool redact) {
  std::string message = what;
  if (redact && IsFileOnDisk(file)) {
    // `file:line: field: what`: the prefix is ours, only `what` may quote the file.
    const std::string prefix = file + ":" + std::to_string(line) + ": " + field + ": ";
    message = message.compare(0, prefix.size(), prefix) == 0
                  ? prefix + RedactQuoted(message.substr(prefix.size()))
                  : RedactQuoted(message);
  }
  return {.code = ErrorCode::kInvalidParams,
          .message = std::move(message),
          .data = Json{{"file", file}, {"line", line}, {"field", field}}};
}

Json Dispatch(const MethodTable& methods, const Request& request, const RequestContext& context,
              const DispatchOptions& options) {
  const auto method = methods.find(request.method);
  if (method == methods.end()) {
    return MakeError(request.id, {.code = ErrorCode::kMethodNotFound,
                                  .message = "unknown method '" + request.method + "'"});
  }
  try {
    return MakeResult(request.id, method->second(request.params, context));
  } catch (const RpcError& e) {
    return MakeError(request.id, e);
  } catch (const InputError& e) {
    return MakeError(request.id, InputErrorToRpc(e.what(), e.file(), e.line(), e.field(),
                                                 options.redact_file_contents));
  } catch (const InterruptedError& e) {
    return MakeError(request.id, {.code = ErrorCode::kCancelled, .message = e.what()});
  } catch (const std::bad_alloc&) {
    return MakeError(request.id, {.code = ErrorCode::kInternalError,
                                  .message = "internal error: out of memory"});
  } catch (const std::exception& e) {
    return MakeError(request.id, {.code = ErrorCode::kInternalError,
                                  .message = std::string("internal error: ") + e.what()});
  }
}

std::string StringParam(const Json& params, std::string_view name, const std::string& fallback) {
  const Json* v = Find(params, name);
  if (v == nullptr) return fallback;
  if (!v->is_string()) throw BadParam(name, "expected a string");
  return v->get<std::string>();
}

double NumberParam(const Json& params, std::string_view name, double fallback) {
  const Json* v = Find(params, name);
  if (v == nullptr) return fallback;
  if (!v->is_number() || !std::isfinite(v->get<double>())) {
    throw BadParam(name, "expected a finite number");
  }
  return v->get<double>();
}

bool BoolParam(const Json& params, std::string_view name, bool fallback) {
  const Json* v = Find(params, name);
  if (v == nullptr) return fallback;
  if (!v->is_boolean()) throw BadParam(name, "expected true or false");
  return v->get<bool>();
}

std::uint64_t UnsignedParam(const Json& params, std::string_view name, std::uint64_t fallback,
                            std::uint64_t max) {
  const Json* v = Find(params, name);
  if (v == nullptr) return fallback;
  // A parsed non-negative integer is unsigned, one built in code may be signed.
  const bool non_negative =
      v->is_number_unsigned() || (v->is_number_integer() && v->get<std::int64_t>() >= 0);
  if (!non_negative || v->get<std::uint64_t>() > max) {
    throw BadParam(name, "expected an integer from 0 to " + std::to_string(max));
  }
  return v->get<std::uint64_t>();
}

std::vector<std::string> StringListParam(const Json& params, std::string_view name) {
  const Json* v = Find(params, name);
  if (v == nullptr) return {};
  if (v->is_string()) return {v->get<std::string>()};
  std::vector<std::string> out;
  if (v->is_array()) {
    for (const Json& e : *v) {
      if (!e.is_string()) throw BadParam(name, "expected a string or an array of strings");
      out.push_back(e.get<std::string>());
    }
    return out;
  }
  throw BadParam(name, "expected a string or an array of strings");
}

void RequireKnownParams(const Json& params, std::initializer_list<std::string_view> known) {
  for (const auto& [key, value] : params.items()) {
    bool found = false;
    for (std::string_view k : known) found = found || k == key;
    if (!found) throw BadParam(key, "unknown parameter");
  }
}

}  // namespace ctamp::service
