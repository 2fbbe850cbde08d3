// Logging to stderr with levels, and a progress line with ETA for long runs.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

namespace shard::log {

enum class Level { debug = 0, info = 1, warning = 2, error = 3, quiet = 4 };

void set_level(Level level);
Level level();
// "debug", "info", "warning", "error"; throws shard::InputError for anything else.
Level parse_level(std::string_view name);

void debug(std::string_view message);
void info(std::string_view message);
void warning(std::string_view message);
void error(std::string_view message);

// A one-line progress display, redrawn in place a few times a second on a terminal. Written to
// a file or a pipe (a workflow's log), it is a plain line every `line_interval` instead, so
// that a long run in the background shows how far it is. Silent below level info.
class Progress {
 public:
  Progress(std::string label, double total, std::chrono::milliseconds line_interval = std::chrono::minutes(1));
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void update(double done, std::string_view detail = {});
  void finish();

 private:
  std::string label_;
  double total_;
  bool active_;
  bool terminal_;
  std::chrono::milliseconds interval_;  // between redraws (terminal) or lines (otherwise)
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

// "1.2 s", "3 min 4 s", "2 h 05 min".
std::string format_duration(double seconds);
// "512 B", "1.5 MiB".
std::string format_bytes(double bytes);
// A quantity with six significant digits and its unit, as the tools read it back: seconds and
// metres with the prefix that puts the number in [1, 1000) ("1 us", "2.5 ms", "40 mm"), every
// other unit plain ("-1e-06 kg"); NaN and infinities as "nan s", "inf m".
std::string format_quantity(double value, std::string_view unit);

}  // namespace shard::log
