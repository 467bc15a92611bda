#include "wiresculpt/pipeline/rpc_message.h"

namespace ws {

namespace {

// The parser's message quotes the bytes it read last, which need not be text: only printable
// ASCII is kept.
std::string printable(std::string_view text) {
  std::string out(text);
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
  return out;
}

}  // namespace

bool parse_rpc_request(std::string_view line, RpcRequest& r, nlohmann::json& error) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(line.begin(), line.end());
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e999
    error = rpc_error(nullptr, kRpcParseError, "parse error: " + printable(e.what()));
    return false;
  }
  const nlohmann::json id = j.is_object() && j.contains("id") ? j["id"] : nlohmann::json(nullptr);
  auto invalid = [&](const std::string& why) {
    const bool id_ok = id.is_null() || id.is_number() || id.is_string();
    error = rpc_error(id_ok ? id : nlohmann::json(nullptr), kRpcInvalidRequest,
                      "invalid request: " + why);
    return false;
  };
  if (!j.is_object()) return invalid("a request is a JSON object");
  if (j.value("jsonrpc", nlohmann::json()) != "2.0") return invalid("\"jsonrpc\" must be \"2.0\"");
  if (!j.contains("method") || !j["method"].is_string())
    return invalid("\"method\" must be a string");
  if (j.contains("id") && !(id.is_null() || id.is_number() || id.is_string()))
    return invalid("\"id\" must be a number, a string or null");
  if (j.contains("params") && !j["params"].is_object() && !j["params"].is_array())
    return invalid("\"params\" must be an object");
  r.notification = !j.contains("id");
  r.id = id;
  r.method = j["method"].get<std::string>();
  r.params = j.contains("params") ? j["params"] : nlohmann::json::object();
  return true;
}

nlohmann::json rpc_result(const nlohmann::json& id, nlohmann::json result) {
  return {{"jsonrpc", "2.0"}, {"id", id}, {"result", std::move(result)}};
}

nlohmann::json rpc_error(const nlohmann::json& id, int code, const std::string& message,
                         nlohmann::json data) {
  nlohmann::json e{{"code", code}, {"message", message}};
  if (!data.is_null()) e["data"] = std::move(data);
  return {{"jsonrpc", "2.0"}, {"id", id}, {"error", std::move(e)}};
}

nlohmann::json rpc_notification(const std::string& method, nlohmann::json params) {
  return {{"jsonrpc", "2.0"}, {"method", method}, {"params", std::move(params)}};
}

}  // namespace ws

namespace ws {

std::string rpc_line(const nlohmann::json& message) {
  return message.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace ws
