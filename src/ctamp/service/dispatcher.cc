#include "ctamp/service/dispatcher.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <new>
#include <set>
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

namespace {

/// The words of the input formats (scene, sequence, robot profile, goal) a field may name, also
/// with a list index ("goal[0]"), and a PDDL error's "column N"; any other part of a field (a
/// key or a name found in the file) is file content.
bool IsFormatWord(std::string_view word) {
  const auto digits = [](std::string_view t) {
    return !t.empty() &&
           std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (word.starts_with("column ") && digits(word.substr(7))) return true;
  if (const std::size_t open = word.find('[');
      open != std::string_view::npos && open > 0 && word.ends_with(']')) {
    if (!digits(word.substr(open + 1, word.size() - open - 2))) return false;
    word = word.substr(0, open);
  }
  static const std::set<std::string, std::less<>> kWords = {
      "name",      "bodies",      "locations",    "objects",
      "initial_q", "size",        "position",     "body",
      "kind",      "radius",      "height",       "grasps",
      "top",       "side",        "bottom",       "delta",
      "epsilon",   "stackable",   "stack_height", "stack_same_orientation",
      "location",  "orientation", "pose",         "x",
      "y",         "z",           "yaw",          "yaw_deg",
      "keyword",   "parameters",  "grasp",        "object",
      "below",     "target",      "angle",        "left",
      "right",     "file",        "yaml",         "scene",
      "sequence",  "pour_box",    "goal",         "on",
      "filled",    "away",        "held"};
  return kWords.contains(word);
}

/// `field` with every dotted part that is not a format word replaced by "...".
std::string RedactField(const std::string& field) {
  std::string out;
  std::size_t start = 0;
  while (start <= field.size()) {
    const std::size_t dot = std::min(field.find('.', start), field.size());
    const std::string_view part = std::string_view(field).substr(start, dot - start);
    if (!out.empty()) out += '.';
    out += IsFormatWord(part) || part.empty() ? std::string(part) : "...";
    start = dot + 1;
  }
  return out;
}

}  // namespace

RpcError InputErrorToRpc(const std::string& what, const std::string& file, int line,
                         const std::string& field, bool redact) {
  if (!redact || !IsFileOnDisk(file)) {
    return {.code = ErrorCode::kInvalidParams,
            .message = what,
            .data = Json{{"file", file}, {"line", line}, {"field", field}}};
  }
  // `file:line: field: what`: the file and line are the request's; the field keeps only
  // format words and `what` loses its quoted text, which may come from the file.
  const std::string prefix = file + ":" + std::to_string(line) + ": " + field + ": ";
  const std::string rest =
      what.compare(0, prefix.size(), prefix) == 0 ? what.substr(prefix.size()) : what;
  const std::string redacted = RedactField(field);
  return {
      .code = ErrorCode::kInvalidParams,
      .message = file + ":" + std::to_string(line) + ": " + redacted + ": " + RedactQuoted(rest),
      .data = Json{{"file", file}, {"line", line}, {"field", redacted}}};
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
