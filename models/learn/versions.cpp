#include "models/learn/versions.h"

#include <linear.h>
#include <torch/version.h>

namespace screener {

nlohmann::ordered_json VersionsJson() {
  return {{"screener", SCREENER_VERSION},
          {"libtorch", TORCH_VERSION},
          {"liblinear", LIBLINEAR_VERSION},
          {"compiler", __VERSION__}};
}

}  // namespace screener
