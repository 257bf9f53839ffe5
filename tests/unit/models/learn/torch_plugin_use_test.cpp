// The libtorch plugin as the learning layer opens it (common/torch_plugin.h):
// built beside this test (build/lib/screener), found from the executable.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/torch_plugin.h"
#include "models/learn/classifier.h"
#include "models/learn/torch_threads.h"

namespace screener {
namespace {

using ::testing::HasSubstr;

TEST(TorchPluginUse, TheMlpClassifierOpensThePlugin) {
  auto mlp = MakeClassifier("mlp");
  ASSERT_TRUE(mlp.ok()) << mlp.status().ToString();
  EXPECT_EQ((*mlp)->name(), "mlp");
  EXPECT_TRUE(TorchPluginLoaded());
}

TEST(TorchPluginUse, AMissingSymbolIsNamed) {
  auto r = TorchPluginSymbol("screener_torch_no_such_entry", "a test");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_THAT(r.status().message(), HasSubstr("has no screener_torch_no_such_entry"));
  EXPECT_THAT(r.status().message(), HasSubstr("needed for a test"));
}

TEST(TorchPluginUse, AThreadsScopeSetsAndRestoresLibtorchsCount) {
  auto get = TorchPluginFunction<TorchGetThreadsFn>(kTorchGetThreadsSymbol, "a test");
  ASSERT_TRUE(get.ok()) << get.status().ToString();
  const int before = (*get)();
  const int inside = before == 1 ? 2 : 1;
  {
    TorchThreadsScope scope(inside);
    EXPECT_EQ((*get)(), inside);
  }
  EXPECT_EQ((*get)(), before);
}

}  // namespace
}  // namespace screener
