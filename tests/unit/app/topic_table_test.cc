// docs/outputs.md's topic table is the code's: the table between the topic-table markers is
// exactly what app/cli/topics.cc generates (`bioforage topics --markdown` prints it).
#include <gtest/gtest.h>

#include <string>

#include "app/cli/commands.h"
#include "tests/util/test_util.h"

namespace bioforage::cli {
namespace {

constexpr char kBegin[] = "<!-- topic-table: begin (generated: bioforage topics --markdown) -->\n";
constexpr char kEnd[] = "<!-- topic-table: end -->";

TEST(TopicTableTest, DocsTableMatchesTheCode) {
  const std::string doc = testing::ReadFile(testing::SourceDir() + "/docs/outputs.md");
  const size_t begin = doc.find(kBegin);
  ASSERT_NE(begin, std::string::npos) << "docs/outputs.md has no line " << kBegin;
  const size_t from = begin + std::string(kBegin).size();
  const size_t end = doc.find(kEnd, from);
  ASSERT_NE(end, std::string::npos) << "docs/outputs.md has no line " << kEnd;
  EXPECT_EQ(doc.substr(from, end - from), TopicTableMarkdown())
      << "docs/outputs.md's topic table is out of date: replace it with the output of "
         "`bioforage topics --markdown`";
}

TEST(TopicTableTest, EveryTopicHasTheScopedIdlTypeName) {
  const std::string table = TopicTableMarkdown();
  for (const char* type : {"SensorFrame", "MotorCommand", "TargetState", "Reward", "TargetContact",
                           "WorldState", "AgentTelemetry"}) {
    EXPECT_NE(table.find(std::string("`bioforage_") + type + "` | `bioforage::msg::" + type + "`"),
              std::string::npos)
        << type << "\n"
        << table;
  }
}

}  // namespace
}  // namespace bioforage::cli
