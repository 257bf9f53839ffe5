// Reading JSON documents field by field with errors that name the field: the
// one reader style behind every typed document's FromJson (BundleManifest,
// BaselinesResult, EvaluationResult). Internal to those .cpp files; the typed
// structs' headers do not expose nlohmann.
//
// Thread-safety: a JsonNode is a read-only view; use it on one thread or share
// it read-only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "common/status.h"

namespace screener::json_fields {

using Json = nlohmann::ordered_json;

// Thrown by the readers below; FromJson catches it (ReadDocument does) and
// returns it as a Status.
struct FieldError {
  std::string message;  // e.g. "missing field 'rows[2].auc'"
};

// A value inside a document with its dotted path ("" is the document itself,
// then "splits.count", "rows[2].auc"). Does not own the JSON it views.
class JsonNode {
 public:
  JsonNode(const Json& value, std::string path) : value_(&value), path_(std::move(path)) {}

  // The member `key`; FieldError if this is not an object or it is missing.
  JsonNode At(const char* key) const;
  // Whether this is an object with member `key`.
  bool Has(const char* key) const;
  // Element i of an array (FieldError if not an array or out of range).
  JsonNode Index(std::size_t i) const;
  // Number of elements of an array (FieldError if not an array).
  std::size_t Size() const;

  // Typed values; FieldError naming the path when of another type.
  double Number() const;
  long long Integer() const;
  std::uint64_t Unsigned() const;
  std::string String() const;
  bool Bool() const;
  // This value as compact JSON text, after checking it is an object.
  std::string ObjectText() const;

  const Json& value() const { return *value_; }
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void Fail(const char* expected) const;
  const Json* value_;
  std::string path_;
};

// Parses `text`, then runs read(root) with the document's root node, turning
// a FieldError or a JSON error into kInvalidArgument prefixed with `what`
// ("evaluation results: missing field 'rows'").
template <typename T, typename ReadFn>
Result<T> ReadDocument(const std::string& text, const std::string& what, ReadFn read) {
  Json doc = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) return Status::InvalidArgument(what + ": not JSON");
  try {
    return read(JsonNode(doc, ""));
  } catch (const FieldError& e) {
    return Status::InvalidArgument(what + ": " + e.message);
  } catch (const nlohmann::json::exception& e) {
    return Status::InvalidArgument(what + ": " + e.what());
  }
}

}  // namespace screener::json_fields
