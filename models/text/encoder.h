// Encoders: response text -> fixed-length float vector.
//
// Every encoder has a stable id (kind + configuration + version, e.g.
// "lexical/v1" or "counts/v1/vocab=3f2a...") that is recorded wherever its
// vectors are stored; a different id never reuses cached vectors. Kinds
// (docs/encoders.md): counts, lexical, fasttext, torchscript.
//
// Empty text is valid input and encodes to a defined vector (documented per
// kind; never NaN). Encode() never returns non-finite values.
//
// Thread-safety: Encode() is const and safe to call concurrently unless the
// kind's header says otherwise.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"

namespace screener {

class Encoder {
 public:
  virtual ~Encoder() = default;

  // Stable id: kind, configuration and version.
  virtual const std::string& id() const = 0;
  // Length of every vector.
  virtual std::size_t dim() const = 0;
  // Names of the dimensions (for feature exports), dim() entries.
  virtual std::vector<std::string> dimension_names() const;

  // Writes dim() floats to `out`. Errors: kInvalidArgument for text that is
  // not valid UTF-8; kInternal for a backend failure (message says which).
  virtual Status Encode(std::string_view text, float* out) const = 0;

  // Encodes `texts` into a row-major texts.size() x dim() matrix. The default
  // calls Encode() per text; backends with batching override it.
  virtual Status EncodeBatch(const std::vector<std::string_view>& texts,
                             std::vector<float>* out) const;
};

}  // namespace screener
