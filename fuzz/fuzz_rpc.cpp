// libFuzzer target for the JSON-RPC request parser of `wiresculpt serve` (pipeline/rpc_message):
// any line gives either a request or an error response, never a crash, and what it gives is a
// well-formed JSON-RPC message.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "wiresculpt/pipeline/rpc_message.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view line(reinterpret_cast<const char*>(data), size);
  ws::RpcRequest request;
  nlohmann::json error;
  if (ws::parse_rpc_request(line, request, error)) {
    // A request: a method name, params an object or array, an id when it is not a notification.
    if (!(request.params.is_object() || request.params.is_array())) std::abort();
    if (!request.notification &&
        !(request.id.is_null() || request.id.is_number() || request.id.is_string()))
      std::abort();
    (void)ws::rpc_line(ws::rpc_result(request.id, request.params));
  } else {
    const int code = error.at("error").at("code").get<int>();
    if (code != ws::kRpcParseError && code != ws::kRpcInvalidRequest) std::abort();
    (void)ws::rpc_line(error);
  }
  return 0;
}
