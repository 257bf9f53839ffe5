// Small JSON text helpers for hot paths that write JSON by hand (JSONL
// writers); everything else uses nlohmann::json.
//
// Thread-safety: pure functions.
#pragma once

#include <string>
#include <string_view>

namespace screener {

// Appends `s` to *out as a JSON string literal (quotes included), escaping
// '"', '\\' and control characters. `s` must be valid UTF-8; bytes >= 0x80
// are copied unchanged.
void AppendJsonString(std::string* out, std::string_view s);

}  // namespace screener
