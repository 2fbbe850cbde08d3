#include "core/log.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <utility>

#include "core/error.hpp"

namespace shard::log {
namespace {
Level current_level = Level::info;

void emit(Level at, std::string_view tag, std::string_view message) {
  if (at < current_level) return;
  std::cerr << tag << message << '\n';
}
}  // namespace

void set_level(Level lvl) { current_level = lvl; }
Level level() { return current_level; }

Level parse_level(std::string_view name) {
  if (name == "debug") return Level::debug;
  if (name == "info") return Level::info;
  if (name == "warning") return Level::warning;
  if (name == "error") return Level::error;
  throw InputError("--log-level: '" + std::string(name) + "' is not one of debug, info, warning, error");
}

void debug(std::string_view message) { emit(Level::debug, "debug: ", message); }
void info(std::string_view message) { emit(Level::info, "", message); }
void warning(std::string_view message) { emit(Level::warning, "warning: ", message); }
void error(std::string_view message) { emit(Level::error, "error: ", message); }

std::string format_duration(double seconds) {
  char buffer[64];
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  if (seconds < 60) {
    std::snprintf(buffer, sizeof buffer, "%.1f s", seconds);
  } else if (seconds < 3600) {
    std::snprintf(buffer, sizeof buffer, "%d min %02d s", static_cast<int>(seconds / 60),
                  static_cast<int>(std::fmod(seconds, 60)));
  } else {
    std::snprintf(buffer, sizeof buffer, "%d h %02d min", static_cast<int>(seconds / 3600),
                  static_cast<int>(std::fmod(seconds, 3600) / 60));
  }
  return buffer;
}

std::string format_bytes(double bytes) {
  static constexpr const char* suffix[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  int k = 0;
  while (bytes >= 1024.0 && k < 4) {
    bytes /= 1024.0;
    ++k;
  }
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, k == 0 ? "%.0f %s" : "%.1f %s", bytes, suffix[k]);
  return buffer;
}

std::string format_quantity(double value, std::string_view unit) {
  char buffer[64];
  const int n = static_cast<int>(unit.size());
  const bool prefixed = unit == "s" || unit == "m";
  if (!prefixed || !std::isfinite(value) || value == 0 || std::abs(value) >= 1.0) {
    std::snprintf(buffer, sizeof buffer, "%.6g %.*s", value, n, unit.data());
    return buffer;
  }
  static constexpr std::pair<double, const char*> prefixes[] = {{1e-3, "m"}, {1e-6, "u"}, {1e-9, "n"}, {1e-12, "p"}};
  for (const auto& [scale, prefix] : prefixes)
    if (std::abs(value) >= scale || scale == 1e-12) {
      std::snprintf(buffer, sizeof buffer, "%.6g %s%.*s", value / scale, prefix, n, unit.data());
      break;
    }
  return buffer;
}

Progress::Progress(std::string label, double total, std::chrono::milliseconds line_interval)
    : label_(std::move(label)),
      total_(total),
      active_(current_level <= Level::info),
      terminal_(isatty(STDERR_FILENO) == 1),
      interval_(terminal_ ? std::chrono::milliseconds(250) : line_interval),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() { finish(); }

void Progress::update(double done, std::string_view detail) {
  if (!active_ || finished_) return;
  auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < interval_) return;
  last_draw_ = now;
  double elapsed = std::chrono::duration<double>(now - start_).count();
  double fraction = total_ > 0 ? std::clamp(done / total_, 0.0, 1.0) : 0.0;
  double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : NAN;
  std::fprintf(stderr, "%s%s %5.1f %%  elapsed %s  ETA %s  %.*s%s", terminal_ ? "\r\033[K" : "", label_.c_str(),
               100.0 * fraction, format_duration(elapsed).c_str(), format_duration(eta).c_str(),
               static_cast<int>(detail.size()), detail.data(), terminal_ ? "" : "\n");
  std::fflush(stderr);
}

void Progress::finish() {
  if (!active_ || finished_) return;
  finished_ = true;
  if (!terminal_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
}

}  // namespace shard::log
