// The session over JSON-RPC 2.0 (https://www.jsonrpc.org/specification): what `wiresculpt serve`
// speaks to the Blender add-on, the Maya plug-in and any other client, one JSON object per line.
// This file is the protocol: parsing a request line, running a method on a Session and making the
// response; the process around it (reading stdin on its own thread, answering `cancel` while a
// long request runs, writing stdout) is the CLI's `serve`. docs/protocol.md documents every method
// and docs/protocol.schema.json is the messages' JSON Schema.
//
// Error codes: the standard -32700 (parse error), -32600 (invalid request), -32601 (method not
// found), -32602 (invalid params: a missing or mistyped parameter, an option out of range, an edit
// that cannot be done; data.key names it), and the application's 2 (the model or another input
// file cannot be used, or an output cannot be written; data.file names it), 130 (cancelled),
// 1 (internal error).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "wiresculpt/core/progress.h"
#include "wiresculpt/pipeline/rpc_message.h"
#include "wiresculpt/pipeline/session.h"

namespace ws {

// The methods (every one but `cancel`, which the process answers itself while a request runs).
class RpcHandler {
 public:
  explicit RpcHandler(Session& session);

  // Runs a request and returns its response (a result or an error; never throws). For a
  // notification the response is made but should not be sent.
  nlohmann::json handle(const RpcRequest& request, const Progress& progress);

  // After `shutdown` the process should end.
  bool shutdown_requested() const { return shutdown_; }

  // Whether a method is one of the protocol's (cancel included).
  static bool is_method(std::string_view method);

 private:
  nlohmann::json dispatch(const RpcRequest& request, const Progress& progress);
  Session& session_;
  bool shutdown_ = false;
};

}  // namespace ws
