// wiresculpt serve: the live session over JSON-RPC 2.0, one JSON object per line on stdin and
// stdout, messages on stderr (pipeline/rpc.h is the protocol; docs/protocol.md documents it).
// Requests run one at a time on a worker thread; this thread reads stdin so that `cancel` is
// answered while a long request runs. A closed stdin cancels what runs and ends the process with
// exit code 0.
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <deque>
#include <iostream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "cli_common.h"
#include "commands.h"
#include "wiresculpt/pipeline/rpc.h"

namespace ws::cli {

namespace {

struct ServeArgs {
  int threads = 0;
};

// Writes whole lines to stdout, one writer at a time; a reader that went away is ignored.
class LineWriter {
 public:
  void write(const nlohmann::json& message) {
    const std::string line = rpc_line(message) + "\n";
    const std::lock_guard<std::mutex> lock(mutex_);
    std::fwrite(line.data(), 1, line.size(), stdout);
    std::fflush(stdout);
  }

 private:
  std::mutex mutex_;
};

// Progress as "progress" notifications, at most ten a second (and always the end of a stage),
// with an estimate of the time the stage has left.
class ProgressNotifier {
 public:
  ProgressNotifier(LineWriter& out, std::atomic<bool>& cancel) : out_(out) {
    progress_.cancel = &cancel;
    progress_.on_progress = [this](std::string_view stage, double fraction) {
      notify(stage, fraction);
    };
    progress_.on_log = [](LogLevel level, std::string_view message) {
      std::fprintf(stderr, "%s%.*s\n", level == LogLevel::kWarning ? "warning: " : "",
                   static_cast<int>(message.size()), message.data());
    };
  }
  const Progress& progress() const { return progress_; }

 private:
  void notify(std::string_view stage, double fraction) {
    using namespace std::chrono;
    const auto now = steady_clock::now();
    if (stage != stage_) {
      stage_ = std::string(stage);
      stage_start_ = now;
    } else if (fraction < 1.0 && now - last_ < milliseconds(100)) {
      return;
    }
    last_ = now;
    const double in_stage = duration<double>(now - stage_start_).count();
    nlohmann::json p{{"stage", stage_}, {"fraction", fraction}};
    p["seconds_left"] = fraction > 0.02 ? nlohmann::json(in_stage * (1.0 - fraction) / fraction)
                                        : nlohmann::json(nullptr);
    out_.write(rpc_notification("progress", std::move(p)));
  }

  LineWriter& out_;
  Progress progress_;
  std::string stage_;
  std::chrono::steady_clock::time_point stage_start_, last_;
};

// The requests read from stdin and not yet run, and whether stdin has ended.
struct Inbox {
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<RpcRequest> requests;
  bool closed = false;
};

void read_requests(Inbox& inbox, LineWriter& out, std::atomic<bool>& cancel,
                   std::atomic<bool>& running) {
  std::string line;
  while (std::getline(std::cin, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    RpcRequest r;
    nlohmann::json error;
    if (!parse_rpc_request(line, r, error)) {
      out.write(error);
      continue;
    }
    if (r.method == "cancel") {  // answered at once, while the request it cancels runs
      const bool was_running = running.load();
      if (was_running) cancel = true;
      if (!r.notification) out.write(rpc_result(r.id, {{"cancelled", was_running}}));
      continue;
    }
    const std::lock_guard<std::mutex> lock(inbox.mutex);
    inbox.requests.push_back(std::move(r));
    inbox.ready.notify_one();
  }
  cancel = true;  // stdin closed: nobody waits for what runs
  const std::lock_guard<std::mutex> lock(inbox.mutex);
  inbox.closed = true;
  inbox.ready.notify_one();
}

int serve(const ServeArgs& args) {
  std::signal(SIGPIPE, SIG_IGN);  // a client that went away must not kill us mid-write
  LineWriter out;
  std::atomic<bool> cancel{false}, running{false};
  Inbox inbox;
  Session session;
  session.set_threads(args.threads);
  RpcHandler handler(session);
  ProgressNotifier notifier(out, cancel);
  std::thread reader(read_requests, std::ref(inbox), std::ref(out), std::ref(cancel),
                     std::ref(running));
  reader.detach();  // it ends with stdin; the process may end first (shutdown)
  while (true) {
    RpcRequest r;
    {
      std::unique_lock<std::mutex> lock(inbox.mutex);
      inbox.ready.wait(lock, [&] { return !inbox.requests.empty() || inbox.closed; });
      if (inbox.requests.empty()) break;  // closed and nothing left
      if (inbox.closed) break;            // closed: what is left has nobody to answer to
      r = std::move(inbox.requests.front());
      inbox.requests.pop_front();
      cancel = false;
      running = true;
    }
    const nlohmann::json response = handler.handle(r, notifier.progress());
    running = false;
    if (!r.notification) out.write(response);
    if (handler.shutdown_requested()) break;
  }
  std::fflush(stdout);
  std::_Exit(0);  // the reader thread may still block on stdin
}

}  // namespace

Command register_serve(CLI::App& app) {
  auto args = std::make_shared<ServeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "serve",
      "The live session over JSON-RPC 2.0 on stdin/stdout, for Blender, Maya and other front "
      "ends (docs/protocol.md)");
  cmd->add_option("--threads", args->threads, "Worker threads (0: all cores); results are the same")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  return [args] { return serve(*args); };
}

}  // namespace ws::cli
