// Times in milliseconds since the Unix epoch, as UTC text for people and
// command output.
//
// Thread-safety: pure functions (gmtime_r), safe from any thread.
#pragma once

#include <cstdint>
#include <string>

namespace screener {

// "2026-12-17T23:40:27Z" (separator 'T', ISO 8601) or "2026-12-17 23:40:27Z"
// (separator ' '), to the second, rounded down.
std::string FormatUtcMs(std::int64_t ms, char separator = 'T');

}  // namespace screener
