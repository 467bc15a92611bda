// JSON-RPC 2.0 messages (https://www.jsonrpc.org/specification) as `wiresculpt serve` reads and
// writes them, one JSON object per line: parsing a request line and making responses and
// notifications. Only nlohmann::json: the fuzz target of the request parser links this alone.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace ws {

enum RpcErrorCode : int {
  kRpcParseError = -32700,
  kRpcInvalidRequest = -32600,
  kRpcMethodNotFound = -32601,
  kRpcInvalidParams = -32602,
  kRpcInputError = 2,
  kRpcCancelled = 130,
  kRpcInternalError = 1,
};

struct RpcRequest {
  nlohmann::json id;          // number, string or null; absent for a notification
  bool notification = false;  // no id: no response is sent
  std::string method;
  nlohmann::json params = nlohmann::json::object();
};

// Parses one line. Returns true and fills `request`, or false and fills `error_response` with the
// response to send (-32700 for text that is not JSON, -32600 for JSON that is not a request).
bool parse_rpc_request(std::string_view line, RpcRequest& request, nlohmann::json& error_response);

nlohmann::json rpc_result(const nlohmann::json& id, nlohmann::json result);
nlohmann::json rpc_error(const nlohmann::json& id, int code, const std::string& message,
                         nlohmann::json data = nullptr);
// A notification from the server: {"jsonrpc": "2.0", "method": ..., "params": ...}.
nlohmann::json rpc_notification(const std::string& method, nlohmann::json params);

// One message as the line sent (without the newline). Text that is not valid UTF-8 (a file name
// or an operating system's message can hold any bytes) is sent with U+FFFD in place of the bad
// bytes instead of failing.
std::string rpc_line(const nlohmann::json& message);

}  // namespace ws
