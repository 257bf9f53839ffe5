// Counting and quoting untrusted text: the length limits of the API are in
// Unicode code points (as JSON Schema's maxLength), and text from a request
// that goes into a log line or an error message is escaped and capped there.
//
// Thread-safety: pure functions.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace screener {

// The number of code points of `s`, which must be valid UTF-8 (IsValidUtf8
// in common/corpus.h); on other bytes it counts the bytes that are not
// continuation bytes (10xxxxxx), so it never exceeds s.size().
std::size_t CountCodePoints(std::string_view s);

// `s` with every byte outside printable ASCII (0x20-0x7e), and '\\' and '"',
// written as \xHH, so the result is one printable line of ASCII whatever the
// input (invalid UTF-8, control bytes, quotes). At most `max_bytes` bytes of
// `s` are kept; a longer `s` is cut there and "...(N bytes)" appended, N its
// full size.
std::string PrintableExcerpt(std::string_view s, std::size_t max_bytes);

}  // namespace screener
