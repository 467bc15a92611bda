// The JSON-RPC request parser and the line writer of `wiresculpt serve` (pipeline/rpc_message).
#include "wiresculpt/pipeline/rpc_message.h"

#include <gtest/gtest.h>

#include <string>

namespace ws {
namespace {

TEST(RpcMessage, ParsesARequestAndANotification) {
  RpcRequest r;
  nlohmann::json error;
  ASSERT_TRUE(parse_rpc_request(R"({"jsonrpc":"2.0","id":7,"method":"undo"})", r, error));
  EXPECT_EQ(r.method, "undo");
  EXPECT_EQ(r.id, 7);
  EXPECT_FALSE(r.notification);
  EXPECT_TRUE(r.params.is_object());
  ASSERT_TRUE(parse_rpc_request(R"({"jsonrpc":"2.0","method":"cancel"})", r, error));
  EXPECT_TRUE(r.notification);
}

TEST(RpcMessage, RejectsWhatIsNotARequest) {
  RpcRequest r;
  nlohmann::json error;
  EXPECT_FALSE(parse_rpc_request(R"({"jsonrpc":"2.0","id":[1],"method":"x"})", r, error));
  EXPECT_EQ(error["error"]["code"], kRpcInvalidRequest);
  EXPECT_TRUE(error["id"].is_null());
  EXPECT_FALSE(parse_rpc_request(R"({"jsonrpc":"1.0","id":3,"method":"x"})", r, error));
  EXPECT_EQ(error["error"]["code"], kRpcInvalidRequest);
  EXPECT_EQ(error["id"], 3);
}

// Bytes that are not UTF-8 in a line that is not JSON: the parser's message quotes them, and the
// response must still be written (this once threw from dump() and ended the server).
TEST(RpcMessage, ParseErrorOfBinaryTextIsAValidLine) {
  RpcRequest r;
  nlohmann::json error;
  const std::string line = std::string("{\"jsonrpc\": \"2.0\", ") + "\xff\xfe\x80 \x01";
  ASSERT_FALSE(parse_rpc_request(line, r, error));
  EXPECT_EQ(error["error"]["code"], kRpcParseError);
  const std::string text = rpc_line(error);
  nlohmann::json back;
  EXPECT_NO_THROW(back = nlohmann::json::parse(text));
  EXPECT_EQ(back["error"]["code"], kRpcParseError);
}

// A number too large for a double is a parse error too (nlohmann throws out_of_range for it).
TEST(RpcMessage, NumberOverflowIsAParseError) {
  RpcRequest r;
  nlohmann::json error;
  ASSERT_FALSE(parse_rpc_request(R"({"jsonrpc":"2.0","id":1e99999,"method":"undo"})", r, error));
  EXPECT_EQ(error["error"]["code"], kRpcParseError);
}

TEST(RpcMessage, LineReplacesBytesThatAreNotUtf8) {
  const nlohmann::json message = rpc_error(1, kRpcInputError, std::string("cannot read m\xff.obj"));
  const std::string text = rpc_line(message);
  const nlohmann::json back = nlohmann::json::parse(text);
  EXPECT_EQ(back["error"]["message"], "cannot read m\xef\xbf\xbd.obj");
  EXPECT_EQ(text.find('\n'), std::string::npos);
}

}  // namespace
}  // namespace ws
