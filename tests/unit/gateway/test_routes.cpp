#include <gtest/gtest.h>

#include <vector>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "comuros/gateway/routes.h"

namespace comuros::gateway {
namespace {

namespace fs = std::filesystem;

// Scratch route files, removed when the test program ends.
struct ScratchFiles {
  std::vector<fs::path> paths;
  ~ScratchFiles() {
    std::error_code ignored;
    for (const fs::path& p : paths) fs::remove(p, ignored);
  }
};
ScratchFiles scratch;

fs::path write(const std::string& text) {
  static int counter = 0;
  const fs::path path = fs::temp_directory_path() / ("routes-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + ".json");
  std::ofstream(path) << text;
  scratch.paths.push_back(path);
  return path;
}

TEST(Routes, TheShippedConfigurationIsValidAndOffline) {
  auto routes = load_routes(fs::path(COMUROS_SOURCE_DIR) / "deploy" / "llm.json");
  ASSERT_TRUE(routes) << routes.error().message;
  for (const char* route : {"planner", "classifier", "robot_code"}) {
    const auto* chain = routes->chain(route);
    ASSERT_NE(chain, nullptr) << route;
    ASSERT_FALSE(chain->empty());
    EXPECT_EQ(chain->front().provider, "builtin");
  }
}

TEST(Routes, ChainsKeepTheirOrder) {
  auto routes = load_routes(write(R"({"routes": {"planner": {"models": ["openai:grok-3@https://api.x.ai/v1", "builtin"]}}})"));
  ASSERT_TRUE(routes) << routes.error().message;
  ASSERT_EQ(routes->chain("planner")->size(), 2u);
  EXPECT_EQ(routes->chain("planner")->at(1).provider, "builtin");
  EXPECT_EQ(routes->chain("vision"), nullptr);
}

TEST(Routes, ErrorsNameTheRoute) {
  auto bad = load_routes(write(R"({"routes": {"planner": {"models": ["gpt"]}}})"));
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("routes.planner.models"), std::string::npos);
  EXPECT_FALSE(load_routes(write(R"({"planner": []})")));
  EXPECT_FALSE(load_routes(write("not json")));
}

TEST(Routes, OneModelForEveryRoute) {
  const auto table = single_model_routes(ModelSpec{"ollama", "llama3", ""});
  for (const char* route : {"planner", "classifier", "robot_code", "vision"}) {
    ASSERT_NE(table.chain(route), nullptr);
    EXPECT_EQ(table.chain(route)->front().model, "llama3");
  }
}

}  // namespace
}  // namespace comuros::gateway
