// Versions of the product and of the libraries behind a result, recorded in
// every result file and bundle manifest.
#pragma once

#include <nlohmann/json.hpp>

namespace screener {

// {"screener": "0.1.0", "libtorch": "1.13.1", "liblinear": 246, "compiler": "..."}
nlohmann::ordered_json VersionsJson();

}  // namespace screener
