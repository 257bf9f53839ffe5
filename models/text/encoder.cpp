#include "models/text/encoder.h"

namespace screener {

std::vector<std::string> Encoder::dimension_names() const {
  std::vector<std::string> names;
  names.reserve(dim());
  for (std::size_t i = 0; i < dim(); ++i) names.push_back("d" + std::to_string(i));
  return names;
}

Status Encoder::EncodeBatch(const std::vector<std::string_view>& texts,
                            std::vector<float>* out) const {
  out->assign(texts.size() * dim(), 0.0f);
  for (std::size_t i = 0; i < texts.size(); ++i)
    SCREENER_RETURN_IF_ERROR(Encode(texts[i], out->data() + i * dim()));
  return Status::Ok();
}

}  // namespace screener
