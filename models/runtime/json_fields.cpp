#include "models/runtime/json_fields.h"

namespace screener::json_fields {

void JsonNode::Fail(const char* expected) const {
  if (path_.empty()) throw FieldError{std::string("the document is not ") + expected};
  throw FieldError{"field '" + path_ + "' is not " + expected};
}

JsonNode JsonNode::At(const char* key) const {
  if (!value_->is_object()) Fail("an object");
  auto it = value_->find(key);
  const std::string path = path_.empty() ? key : path_ + "." + key;
  if (it == value_->end()) throw FieldError{"missing field '" + path + "'"};
  return JsonNode(*it, path);
}

bool JsonNode::Has(const char* key) const { return value_->is_object() && value_->contains(key); }

JsonNode JsonNode::Index(std::size_t i) const {
  if (!value_->is_array()) Fail("an array");
  const std::string path = path_ + "[" + std::to_string(i) + "]";
  if (i >= value_->size()) throw FieldError{"missing field '" + path + "'"};
  return JsonNode((*value_)[i], path);
}

std::size_t JsonNode::Size() const {
  if (!value_->is_array()) Fail("an array");
  return value_->size();
}

double JsonNode::Number() const {
  if (!value_->is_number()) Fail("a number");
  return value_->get<double>();
}

long long JsonNode::Integer() const {
  if (!value_->is_number_integer()) Fail("an integer");
  return value_->get<long long>();
}

std::uint64_t JsonNode::Unsigned() const {
  if (!value_->is_number_unsigned() &&
      !(value_->is_number_integer() && value_->get<long long>() >= 0))
    Fail("a non-negative integer");
  return value_->get<std::uint64_t>();
}

std::string JsonNode::String() const {
  if (!value_->is_string()) Fail("a string");
  return value_->get<std::string>();
}

bool JsonNode::Bool() const {
  if (!value_->is_boolean()) Fail("a boolean");
  return value_->get<bool>();
}

std::string JsonNode::ObjectText() const {
  if (!value_->is_object()) Fail("an object");
  return value_->dump();
}

}  // namespace screener::json_fields
