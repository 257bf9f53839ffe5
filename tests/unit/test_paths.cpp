#include "tests/unit/test_paths.h"

namespace screener::testing {

std::string SourcePath(const std::string& relative) {
  return std::string(SCREENER_SOURCE_DIR) + "/" + relative;
}

}  // namespace screener::testing
