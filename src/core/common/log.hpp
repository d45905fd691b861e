// Process-wide log sink for warnings from the core (e.g. a layout keypoint left
// unattached). The C shim installs the user's callback; the default prints
// warnings and errors to stderr.
#pragma once

#include <string>

namespace mvfit {

enum class LogLevel : int { debug = 0, info = 1, warning = 2, error = 3 };

using LogSink = void (*)(int level, const char* message, void* payload);

void log_set_sink(LogSink sink, void* payload, LogLevel min_level);
void log(LogLevel level, const std::string& message);
inline void warn(const std::string& message) { log(LogLevel::warning, message); }

}  // namespace mvfit
