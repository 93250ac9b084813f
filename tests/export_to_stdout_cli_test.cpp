// `agvsim layout export DIR --format lif|opentcs -o -`: the document is
// standard output, so it must be all that is there; what the command says
// about it ("wrote ...", notes) goes to stderr (issue 16).
#include "support/cli_runner.hpp"
#include "support/xml_check.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

namespace agvsim::testing {
namespace {

const std::string kPaper = std::string(AGVSIM_SOURCE_DIR) + "/data/paper";

class ExportToStdout : public CliTest {};

TEST_F(ExportToStdout, TheLifDocumentIsAllThatStandardOutputHolds) {
  for (const char* version : {"1.0.0", "2.0.0"}) {
    SCOPED_TRACE(version);
    const auto run = agvsim("layout export " + quoted(kPaper) + " --format lif --lif-version " + version + " -o -");
    ASSERT_EQ(run.exit_code, 0) << run.err;
    nlohmann::json document;
    EXPECT_NO_THROW(document = nlohmann::json::parse(run.out)) << run.out.substr(run.out.size() > 300 ? run.out.size() - 300 : 0);
    EXPECT_TRUE(document.is_object());
    EXPECT_NE(run.err.find("wrote - (LIF"), std::string::npos) << run.err;
  }
}

TEST_F(ExportToStdout, TheOpenTcsModelIsAllThatStandardOutputHolds) {
  const auto run = agvsim("layout export " + quoted(kPaper) + " --format opentcs -o -");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto xml = test::parse_xml(run.out);
  EXPECT_TRUE(xml.ok()) << xml.problem;
  EXPECT_NE(run.err.find("wrote - (openTCS"), std::string::npos) << run.err;
}

TEST_F(ExportToStdout, AnExportToAFileStillSaysWhatItWroteOnStandardOutput) {
  const auto run = agvsim("layout export " + quoted(kPaper) + " --format lif -o " + quoted(path("paper.lif.json")));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out.rfind("wrote " + path("paper.lif.json"), 0), 0U) << run.out;
}

}  // namespace
}  // namespace agvsim::testing
