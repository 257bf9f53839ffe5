// Writes a JSON text straight into a string, without building a document
// first (the response bodies of common/api/v1.h; docs/server.md, "Bodies").
// The output is byte for byte what nlohmann::ordered_json's dump() gives for
// the same values in the same order: strings escaped as it escapes them
// (", \, \b \f \n \r \t, other control bytes as \u00xx, everything else as it
// is), numbers in its shortest round-trip form (its own to_chars), NaN and
// infinities as null. A string that is not valid UTF-8 has each bad sequence
// replaced by U+FFFD, as dump() does with error_handler_t::replace.
//
// Usage: the caller opens and closes objects and arrays in order and gives a
// Key before each member's value; a mismatch is a programming error (checked
// by assert in debug builds only).
//
// Thread-safety: one writer per thread. Ownership: Take() moves the text out.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace screener::api {

class JsonWriter {
 public:
  JsonWriter() { out_.reserve(512); }

  JsonWriter& BeginObject() { return Open('{'); }
  JsonWriter& EndObject() { return Close('}'); }
  JsonWriter& BeginArray() { return Open('['); }
  JsonWriter& EndArray() { return Close(']'); }
  // The next member's name (inside an object).
  JsonWriter& Key(std::string_view name);

  JsonWriter& String(std::string_view s);
  JsonWriter& Int(std::int64_t v);
  JsonWriter& Double(double v);
  JsonWriter& Bool(bool v);
  JsonWriter& Null();
  JsonWriter& Strings(const std::vector<std::string>& items);  // an array of strings

  // Key(name) and the value, for the common case.
  JsonWriter& Field(std::string_view name, std::string_view s) { return Key(name).String(s); }
  JsonWriter& Field(std::string_view name, const char* s) { return Key(name).String(s); }
  JsonWriter& Field(std::string_view name, const std::string& s) { return Key(name).String(s); }
  JsonWriter& Field(std::string_view name, bool v) { return Key(name).Bool(v); }
  JsonWriter& Field(std::string_view name, int v) { return Key(name).Int(v); }
  JsonWriter& Field(std::string_view name, std::int64_t v) { return Key(name).Int(v); }
  JsonWriter& Field(std::string_view name, std::size_t v) {
    return Key(name).Int(static_cast<std::int64_t>(v));
  }
  JsonWriter& Field(std::string_view name, double v) { return Key(name).Double(v); }

  std::string Take() { return std::move(out_); }

 private:
  JsonWriter& Open(char c);
  JsonWriter& Close(char c);
  void BeforeValue();
  void Escaped(std::string_view s);

  std::string out_;
  // Per open container: whether a member or element was written already.
  std::vector<bool> nonempty_;
  bool after_key_ = false;
};

}  // namespace screener::api
