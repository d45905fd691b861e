#include "core/common/log.hpp"

#include <cstdio>
#include <mutex>

namespace mvfit {
namespace {

struct SinkState {
  std::mutex mutex;
  LogSink sink = nullptr;
  void* payload = nullptr;
  LogLevel min_level = LogLevel::warning;
};

SinkState& state() {
  static SinkState s;
  return s;
}

}  // namespace

void log_set_sink(LogSink sink, void* payload, LogLevel min_level) {
  SinkState& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  s.sink = sink;
  s.payload = payload;
  s.min_level = min_level;
}

void log(LogLevel level, const std::string& message) {
  SinkState& s = state();
  LogSink sink;
  void* payload;
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    if (static_cast<int>(level) < static_cast<int>(s.min_level)) return;
    sink = s.sink;
    payload = s.payload;
  }
  if (sink) {
    sink(static_cast<int>(level), message.c_str(), payload);
  } else {
    static const char* names[] = {"debug", "info", "warning", "error"};
    std::fprintf(stderr, "mvfit %s: %s\n", names[static_cast<int>(level) & 3], message.c_str());
  }
}

}  // namespace mvfit
