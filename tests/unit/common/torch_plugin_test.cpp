#include "common/torch_plugin.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <string>

namespace screener {
namespace {

using ::testing::HasSubstr;

TEST(TorchPlugin, DefaultPathIsBesideTheExecutable) {
  unsetenv("SCREENER_TORCH_PLUGIN");
  const std::string exe_dir =
      std::filesystem::read_symlink("/proc/self/exe").parent_path().string();
  EXPECT_EQ(TorchPluginPath(), exe_dir + "/../lib/screener/libscreener-torch.so");
}

// This binary opens no plugin otherwise, so the first open is this test's.
TEST(TorchPlugin, AMissingPluginIsAnErrorNamingThePathAndTheFeature) {
  setenv("SCREENER_TORCH_PLUGIN", "/nonexistent/libscreener-torch.so", 1);
  EXPECT_EQ(TorchPluginPath(), "/nonexistent/libscreener-torch.so");
  auto r = TorchPluginSymbol("screener_torch_get_num_threads", "the test feature");
  unsetenv("SCREENER_TORCH_PLUGIN");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_THAT(r.status().message(), HasSubstr("the test feature needs libtorch"));
  EXPECT_THAT(r.status().message(), HasSubstr("/nonexistent/libscreener-torch.so"));
  EXPECT_THAT(r.status().message(), HasSubstr("SCREENER_TORCH_PLUGIN"));
  EXPECT_FALSE(TorchPluginLoaded());
}

}  // namespace
}  // namespace screener
