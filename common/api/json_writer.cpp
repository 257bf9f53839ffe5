#include "common/api/json_writer.h"

#include <cassert>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

#include "common/corpus.h"

namespace screener::api {

JsonWriter& JsonWriter::Open(char c) {
  BeforeValue();
  out_.push_back(c);
  nonempty_.push_back(false);
  return *this;
}

JsonWriter& JsonWriter::Close(char c) {
  assert(!nonempty_.empty() && !after_key_);
  nonempty_.pop_back();
  out_.push_back(c);
  return *this;
}

JsonWriter& JsonWriter::Key(std::string_view name) {
  assert(!nonempty_.empty() && !after_key_);
  if (nonempty_.back()) out_.push_back(',');
  nonempty_.back() = true;
  Escaped(name);
  out_.push_back(':');
  after_key_ = true;
  return *this;
}

// A value inside an array is separated from the one before it; after a
// key, the key wrote the separator.
void JsonWriter::BeforeValue() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (nonempty_.empty()) return;  // the top-level value
  if (nonempty_.back()) out_.push_back(',');
  nonempty_.back() = true;
}

JsonWriter& JsonWriter::String(std::string_view s) {
  BeforeValue();
  Escaped(s);
  return *this;
}

JsonWriter& JsonWriter::Int(std::int64_t v) {
  BeforeValue();
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out_.append(buf, r.ptr);
  return *this;
}

JsonWriter& JsonWriter::Double(double v) {
  BeforeValue();
  if (!std::isfinite(v)) {
    out_ += "null";
    return *this;
  }
  char buf[64];
  // nlohmann's own formatting (what dump() writes), so bodies do not change.
  char* end = nlohmann::detail::to_chars(buf, buf + sizeof buf, v);
  out_.append(buf, end);
  return *this;
}

JsonWriter& JsonWriter::Bool(bool v) {
  BeforeValue();
  out_ += v ? "true" : "false";
  return *this;
}

JsonWriter& JsonWriter::Null() {
  BeforeValue();
  out_ += "null";
  return *this;
}

JsonWriter& JsonWriter::Strings(const std::vector<std::string>& items) {
  BeginArray();
  for (const std::string& s : items) String(s);
  return EndArray();
}

void JsonWriter::Escaped(std::string_view s) {
  if (!IsValidUtf8(s)) {  // rare: nlohmann's replacement of the bad bytes
    out_ += nlohmann::json(std::string(s))
                .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    return;
  }
  static constexpr char kHex[] = "0123456789abcdef";
  out_.push_back('"');
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"':
        out_ += "\\\"";
        break;
      case '\\':
        out_ += "\\\\";
        break;
      case '\b':
        out_ += "\\b";
        break;
      case '\f':
        out_ += "\\f";
        break;
      case '\n':
        out_ += "\\n";
        break;
      case '\r':
        out_ += "\\r";
        break;
      case '\t':
        out_ += "\\t";
        break;
      default:
        if (c < 0x20) {
          out_ += "\\u00";
          out_.push_back(kHex[c >> 4]);
          out_.push_back(kHex[c & 0xf]);
        } else {
          out_.push_back(ch);
        }
    }
  }
  out_.push_back('"');
}

}  // namespace screener::api
