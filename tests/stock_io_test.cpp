// stock.csv: the starting stock of rack slots, keyed by rack node id; every
// bad row refused with its line.
#include "agvsim/io/input_error.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/stock_io.hpp"
#include "io_test_files.hpp"

#include <gtest/gtest.h>

namespace agvsim {
namespace {

using test::diagnostics_of;
using test::has_diagnostic;

const std::string kSmallWarehouse = std::string(AGVSIM_TEST_DATA_DIR) + "/io/small_warehouse";
constexpr const char* kHeader = "node,capacity,fill\n";

// The small warehouse has racks A1 and A2 (both also called "Rack") and doors D1, D2.
class StockFileTest : public ::testing::Test {
 protected:
  std::string write(const std::string& text) { return dir_.write("stock.csv", text); }
  std::vector<std::string> problems(const std::string& text) {
    const std::string path = write(text);
    return diagnostics_of([&] { load_rack_stock(path, warehouse_); });
  }
  std::string at(std::size_t line) const {
    return dir_.path("stock.csv") + ":" + std::to_string(line) + ": ";
  }

  test::ScratchFolder dir_;
  Layout warehouse_ = load_layout_folder(kSmallWarehouse);
};

TEST_F(StockFileTest, ReadsEachListedRackSlot) {
  const auto stock = load_rack_stock(write("fill,node,capacity\n3,A1,10\n0,A2,0\n"), warehouse_);
  ASSERT_EQ(stock.size(), 2u);
  const auto& a1 = stock.at(*warehouse_.find("A1"));
  EXPECT_EQ(a1.capacity, 10);
  EXPECT_EQ(a1.fill, 3);
  const auto& a2 = stock.at(*warehouse_.find("A2"));
  EXPECT_EQ(a2.capacity, 0);
  EXPECT_EQ(a2.fill, 0);
}

TEST_F(StockFileTest, HeaderOnlyMeansNoSlotsListed) {
  EXPECT_TRUE(load_rack_stock(write(kHeader), warehouse_).empty());
}

TEST_F(StockFileTest, RefusesANodeThatIsNotARackNodeId) {
  const auto lines = problems(std::string(kHeader) + "Z9,5,1\nD1,5,1\nRack,5,1\nDock,5,1\n");
  EXPECT_TRUE(has_diagnostic(lines, at(2), "node 'Z9' is not a node id of the layout"));
  EXPECT_TRUE(has_diagnostic(lines, at(3), "node 'D1' is a door node, not a rack node"));
  EXPECT_TRUE(has_diagnostic(lines, at(4), "node 'Rack' is an alias of 2 nodes"));
  EXPECT_TRUE(has_diagnostic(lines, at(5), "node 'Dock' is an alias of node 'D1'"));
}

TEST_F(StockFileTest, RefusesACapacityThatIsNotAWholeNumberAtLeastZero) {
  const auto lines = problems(std::string(kHeader) + "A1,-1,0\nA2,1.5,0\n");
  EXPECT_TRUE(has_diagnostic(lines, at(2), "capacity must not be negative, got -1"));
  EXPECT_TRUE(has_diagnostic(lines, at(3), "capacity '1.5' is not a whole number"));
}

TEST_F(StockFileTest, RefusesAFillOutsideZeroToCapacity) {
  const auto lines = problems(std::string(kHeader) + "A1,4,5\nA2,4,-1\n");
  EXPECT_TRUE(has_diagnostic(lines, at(2), "fill 5 is more than the capacity 4"));
  EXPECT_TRUE(has_diagnostic(lines, at(3), "fill must not be negative, got -1"));
}

TEST_F(StockFileTest, RefusesMissingValues) {
  const auto lines = problems(std::string(kHeader) + "A1,,1\nA2,4\n");
  EXPECT_TRUE(has_diagnostic(lines, at(2), "missing value for 'capacity'"));
  EXPECT_TRUE(has_diagnostic(lines, at(3), "missing value for 'fill'"));
}

TEST_F(StockFileTest, RefusesASlotListedTwice) {
  const auto lines = problems(std::string(kHeader) + "A1,4,1\nA2,4,1\nA1,6,2\n");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_TRUE(has_diagnostic(lines, at(4), "node 'A1' is listed twice (first on line 2)"));
}

TEST_F(StockFileTest, ReportsEveryBadRowAndOnlyThose) {
  const auto lines = problems(std::string(kHeader) + "A1,4,9\nA2,4,1\nQ,4,1\n");
  EXPECT_EQ(lines.size(), 2u);
  EXPECT_TRUE(has_diagnostic(lines, at(2), "fill 9"));
  EXPECT_TRUE(has_diagnostic(lines, at(4), "node 'Q'"));
}

TEST_F(StockFileTest, RefusesUnknownAndMissingColumns) {
  EXPECT_TRUE(has_diagnostic(problems("node,capacity,fill,colour\n"), at(1), "unknown column 'colour'"));
  EXPECT_TRUE(has_diagnostic(problems("node,capacity\nA1,4\n"), at(1), "missing required column 'fill'"));
}

TEST(StockFile, MissingFileIsNamedAsGiven) {
  const Layout layout = load_layout_folder(kSmallWarehouse);
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { load_rack_stock("no/such/stock.csv", layout); }),
                             "no/such/stock.csv: ", "no such file"));
}

}  // namespace
}  // namespace agvsim
