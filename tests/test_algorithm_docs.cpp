// docs/algorithms.md holds each algorithm's settings table exactly as the code declares it
// (harness/algorithm_docs.h): a setting added, renamed, re-ranged or re-described in code
// without scripts/update-algorithm-docs.sh fails here.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "algorithms/registry.h"
#include "harness/algorithm_docs.h"

namespace gibench {
namespace {

std::string algorithms_page() {
  std::ifstream in(std::string(GIBENCH_SOURCE_DIR) + "/docs/algorithms.md");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(AlgorithmDocs, EverySettingsTableIsTheGeneratedOne) {
  const std::string page = algorithms_page();
  ASSERT_FALSE(page.empty());
  for (const AlgorithmEntry& entry : algorithm_table()) {
    const std::string table = settings_table_markdown(entry.info());
    EXPECT_NE(page.find(table), std::string::npos)
        << "docs/algorithms.md does not hold the current settings table of '" << entry.info().name
        << "'; run scripts/update-algorithm-docs.sh. Expected:\n"
        << table;
  }
}

TEST(AlgorithmDocs, TheTableChangesWithTheDeclaration) {
  // The check above is not vacuous: any change to a declared setting changes the text.
  AlgorithmInfo info = algorithm_table().front().info();
  const std::string before = settings_table_markdown(info);
  ASSERT_FALSE(info.settings.empty());
  info.settings.front().maximum += 1.0;
  EXPECT_NE(settings_table_markdown(info), before);
  info = algorithm_table().front().info();
  info.settings.front().description += " (changed)";
  EXPECT_NE(settings_table_markdown(info), before);
  EXPECT_EQ(settings_table_markdown(algorithm_table().front().info()), before);
}

}  // namespace
}  // namespace gibench
