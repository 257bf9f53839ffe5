// The libtorch plugin as the learning layer opens it (common/torch_plugin.h):
// built beside this test (build/lib/screener), found from the executable.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>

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

// In a fresh process (the threadsafe death-test style re-runs this binary),
// so the plugin is opened there for the first time.
TEST(TorchPluginUseDeathTest, APluginOfAnotherBuildIsRefused) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        ExpectTorchPluginBuild("0.0.0 another-commit Release");
        auto r = TorchPluginSymbol("screener_torch_get_num_threads", "a test");
        std::cerr << r.status().message() << "\n";
        std::exit(r.ok() ? 0 : 3);
      },
      ::testing::ExitedWithCode(3),
      "is from another build \\(.*; this program: 0.0.0 another-commit Release\\)");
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
