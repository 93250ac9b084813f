// `agvsim orders generate` as a user runs it: the file it writes, its
// reproducibility, and the usage errors that leave no file behind.
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "support/cli_runner.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace {

namespace fs = std::filesystem;

const std::string kSource = AGVSIM_SOURCE_DIR;
const std::string kPaper = kSource + "/data/paper";

using agvsim::testing::quoted;
using agvsim::testing::read_text;

class OrdersCli : public agvsim::testing::CliTest {
 protected:
  agvsim::testing::CliRun generate(const std::string& arguments, const std::string& output) const {
    return agvsim("orders generate " + arguments + " -o " + quoted(path(output)));
  }
};

TEST_F(OrdersCli, GenerateWritesOrdersThatTheTaskReaderAccepts) {
  const auto run = generate("--hours 2 --rate 60 --seed 3", "orders.csv");
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const auto paper = agvsim::load_layout_folder(kPaper);
  const auto orders = agvsim::load_tasks(path("orders.csv"), paper);
  EXPECT_GT(orders.size(), 60u);
  EXPECT_LT(orders.size(), 180u);
  for (const auto& o : orders) {
    EXPECT_LT(o.release_s, 2 * 3600.0) << o.id;
    ASSERT_TRUE(o.due_s.has_value()) << o.id;
    EXPECT_DOUBLE_EQ(*o.due_s, o.release_s + 3600.0) << o.id;
  }
  EXPECT_NE(run.out.find("wrote " + path("orders.csv") + ": " + std::to_string(orders.size()) + " orders"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("delivered "), std::string::npos) << run.out;
  EXPECT_TRUE(run.err.empty()) << run.err;
  for (const auto& entry : fs::directory_iterator(scratch())) {
    EXPECT_NE(entry.path().extension(), ".partial") << "left behind: " << entry.path();
  }
}

TEST_F(OrdersCli, TheSameSeedWritesAByteIdenticalFile) {
  const std::string options = "--hours 1 --rate 100 --profile waves --mix 1:1:1 --seed 9";
  ASSERT_EQ(generate(options, "a.csv").exit_code, 0);
  ASSERT_EQ(generate(options, "b.csv").exit_code, 0);
  ASSERT_EQ(generate("--hours 1 --rate 100 --profile waves --mix 1:1:1 --seed 10", "c.csv").exit_code, 0);
  EXPECT_EQ(read_text(path("a.csv")), read_text(path("b.csv")));
  EXPECT_NE(read_text(path("a.csv")), read_text(path("c.csv")));
}

TEST_F(OrdersCli, TheMixDecidesWhichTypesAppear) {
  ASSERT_EQ(generate("--hours 1 --rate 100 --mix 0:1:0", "orders.csv").exit_code, 0);
  const auto orders = agvsim::load_tasks(path("orders.csv"), agvsim::load_layout_folder(kPaper));
  ASSERT_FALSE(orders.empty());
  for (const auto& o : orders) EXPECT_EQ(o.type, agvsim::TaskType::transported) << o.id;
}

TEST_F(OrdersCli, NoDueLeavesTheDueTimesEmpty) {
  ASSERT_EQ(generate("--hours 1 --rate 50 --no-due", "orders.csv").exit_code, 0);
  const auto orders = agvsim::load_tasks(path("orders.csv"), agvsim::load_layout_folder(kPaper));
  ASSERT_FALSE(orders.empty());
  for (const auto& o : orders) EXPECT_FALSE(o.due_s.has_value()) << o.id;
  EXPECT_EQ(generate("--hours 1 --rate 50 --no-due --due-after 60", "both.csv").exit_code, 2);
}

TEST_F(OrdersCli, ABadMixIsAUsageErrorAndWritesNoFile) {
  for (const std::string mix : {"1:2", "a:b:c", "0:0:0", "1:-1:1", "1:2:3:4", "1::2"}) {
    const auto run = generate("--hours 1 --rate 10 --mix " + quoted(mix), "orders.csv");
    EXPECT_EQ(run.exit_code, 2) << mix << ": " << run.out << run.err;
    EXPECT_NE(run.err.find("delivered:transported:relocated"), std::string::npos) << mix << ": " << run.err;
    EXPECT_FALSE(fs::exists(path("orders.csv"))) << mix;
  }
}

TEST_F(OrdersCli, OtherBadOptionsAreUsageErrors) {
  EXPECT_EQ(generate("--rate 10", "orders.csv").exit_code, 2);               // --hours is required
  EXPECT_EQ(generate("--hours 1", "orders.csv").exit_code, 2);               // --rate too
  EXPECT_EQ(generate("--hours 0 --rate 10", "orders.csv").exit_code, 2);
  EXPECT_EQ(generate("--hours 1 --rate=-3", "orders.csv").exit_code, 2);
  EXPECT_EQ(generate("--hours 1 --rate 10 --amplitude 2", "orders.csv").exit_code, 2);
  const auto run = generate("--hours 1 --rate 10 --profile tidal", "orders.csv");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("unknown profile 'tidal'"), std::string::npos) << run.err;
  EXPECT_EQ(agvsim("orders generate --hours 1 --rate 10").exit_code, 2);  // -o is required
  EXPECT_FALSE(fs::exists(path("orders.csv")));
}

TEST_F(OrdersCli, ALayoutWithoutDoorsIsRefusedWithTheReason) {
  const std::string map = std::string(AGVSIM_TEST_DATA_DIR) + "/io/tiny.map";
  const auto run = generate("--layout " + quoted(map) + " --hours 1 --rate 10", "orders.csv");
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.err.find("no door node"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(path("orders.csv")));
}

// data/paper/README.md names the command that wrote data/paper/orders.csv.
TEST_F(OrdersCli, TheShippedPaperOrdersAreWhatTheDocumentedCommandWrites) {
  const std::string options = "--hours 8 --rate 125 --profile flat --seed 1";
  EXPECT_NE(read_text(kPaper + "/README.md").find("agvsim orders generate " + options + " -o data/paper/orders.csv"),
            std::string::npos);
  ASSERT_EQ(generate(options, "orders.csv").exit_code, 0);
  EXPECT_EQ(read_text(path("orders.csv")), read_text(kPaper + "/orders.csv"));
}

}  // namespace
