// The replay page in a real browser: the paper scenario simulated with
// --trace, written by `agvsim replay`, opened in Debian's headless Chromium
// with #autoplay. The page reports what it did on <body> (data-replay-*),
// which --dump-dom shows; a screenshot proves it draws. Skipped when
// chromium is not installed (bash .ci/install-deps installs it).
#include "support/cli_runner.hpp"

#include "agvsim/io/result_store.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

using agvsim::testing::quoted;
using agvsim::testing::read_text;

std::optional<fs::path> find_chromium() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  std::stringstream folders(path);
  for (std::string folder; std::getline(folders, folder, ':');) {
    for (const char* name : {"chromium", "chromium-browser"}) {
      const fs::path candidate = fs::path(folder) / name;
      std::error_code ignored;
      if (fs::is_regular_file(candidate, ignored)) return candidate;
    }
  }
  return std::nullopt;
}

// The value of data-NAME on the dumped page's <body>; "" when absent.
std::string body_attribute(const std::string& dom, const std::string& name) {
  const auto begin = dom.find("<body");
  const std::string body = dom.substr(begin, dom.find('>', begin) - begin);
  std::smatch match;
  return std::regex_search(body, match, std::regex(" data-" + name + "=\"([^\"]*)\"")) ? match[1].str() : "";
}

double number_attribute(const std::string& dom, const std::string& name) {
  const std::string text = body_attribute(dom, name);
  return text.empty() ? -1.0 : std::stod(text);
}

class ReplayInBrowser : public agvsim::testing::CliTest {
 protected:
  void SetUp() override {
    chromium_ = find_chromium();
    if (!chromium_) {
      GTEST_SKIP() << "chromium is not installed; install it with `bash .ci/install-deps` "
                      "(or apt-get install chromium) to run the browser tests";
    }
    const auto simulated = agvsim("simulate --trace --db " + quoted(path("run.sqlite")));
    ASSERT_EQ(simulated.exit_code, 0) << simulated.out << simulated.err;
    const auto replayed = agvsim("replay --db " + quoted(path("run.sqlite")) + " --run 1 -o " +
                                 quoted(path("run.html")));
    ASSERT_EQ(replayed.exit_code, 0) << replayed.out << replayed.err;
  }

  // Headless Chromium on the page with `fragment`, virtual time so the test
  // does not depend on the machine's speed; returns its stdout.
  std::string chromium(const std::string& fragment, const std::string& action) const {
    const std::string url = "file://" + path("run.html") + fragment;
    const std::string command = quoted(chromium_->string()) +
                                " --headless=new --no-sandbox --disable-gpu --disable-dev-shm-usage"
                                " --no-first-run --user-data-dir=" + quoted(path("profile")) +
                                " --virtual-time-budget=5000 " + action + " " + quoted(url) + " >" +
                                quoted(path("chromium.out")) + " 2>" + quoted(path("chromium.err"));
    const int status = std::system(command.c_str());
    EXPECT_EQ(status, 0) << read_text(path("chromium.err"));
    return read_text(path("chromium.out"));
  }

  std::optional<fs::path> chromium_;
};

TEST_F(ReplayInBrowser, AutoplayLoadsPlaysAndMovesTheFleetWithoutErrors) {
  const std::string dom = chromium("#autoplay", "--dump-dom");
  ASSERT_NE(dom.find("<body"), std::string::npos) << dom.substr(0, 2000);
  EXPECT_EQ(body_attribute(dom, "replay-errors"), "0") << dom.substr(0, 4000);
  const std::string state = body_attribute(dom, "replay-state");
  EXPECT_TRUE(state == "playing" || state == "ended") << state;

  // The embedded data arrived whole: the paper's 30 AGVs and every stored event.
  const agvsim::ResultStore store(path("run.sqlite"));
  const auto events = store.query("SELECT count(*) FROM events WHERE run_id = 1").at(0).at(0);
  EXPECT_EQ(body_attribute(dom, "replay-agvs"), "30");
  EXPECT_EQ(body_attribute(dom, "replay-events"), events);

  // 5 s of virtual time at 100x: the clock is far past the start, the frames
  // many, and the AGVs have left their park spots.
  EXPECT_GT(number_attribute(dom, "replay-time-s"), 100.0);
  EXPECT_GT(number_attribute(dom, "replay-frames"), 20.0);
  EXPECT_GE(number_attribute(dom, "replay-moved-agvs"), 25.0);
  EXPECT_NE(dom.find("id=\"replay-errors\" role=\"alert\" hidden"), std::string::npos)
      << "the error box is shown";
  EXPECT_NE(dom.find("class=\"agv state-"), std::string::npos) << "no AGV markers drawn";
}

TEST_F(ReplayInBrowser, WithoutAutoplayThePageWaitsAtTimeZero) {
  const std::string dom = chromium("", "--dump-dom");
  EXPECT_EQ(body_attribute(dom, "replay-state"), "ready");
  EXPECT_EQ(body_attribute(dom, "replay-errors"), "0");
  EXPECT_EQ(number_attribute(dom, "replay-time-s"), 0.0);
  EXPECT_EQ(body_attribute(dom, "replay-moved-agvs"), "0");
}

TEST_F(ReplayInBrowser, AMomentInTheUrlOpensThePausedRunThere) {
  const std::string dom = chromium("#t=200", "--dump-dom");
  EXPECT_EQ(body_attribute(dom, "replay-errors"), "0");
  EXPECT_EQ(body_attribute(dom, "replay-state"), "paused");
  EXPECT_EQ(body_attribute(dom, "replay-time-s"), "200.000");
  EXPECT_EQ(body_attribute(dom, "replay-frames"), "0") << "seeking is not playing";
  EXPECT_GE(number_attribute(dom, "replay-moved-agvs"), 25.0);
}

// The error channel the other tests rely on does report: a page whose data
// is cut short says so on the page and in data-replay-errors.
TEST_F(ReplayInBrowser, ABrokenPageShowsItsErrorInsteadOfPlaying) {
  std::string page = read_text(path("run.html"));
  const std::string data_tag = "id=\"replay-data\">";
  const auto data = page.find(data_tag);
  ASSERT_NE(data, std::string::npos);
  page.insert(data + data_tag.size(), "{cut short");
  std::ofstream(path("run.html"), std::ios::binary | std::ios::trunc) << page;
  const std::string dom = chromium("#autoplay", "--dump-dom");
  EXPECT_EQ(body_attribute(dom, "replay-state"), "error");
  EXPECT_EQ(body_attribute(dom, "replay-errors"), "1");
  EXPECT_NE(dom.find("JavaScript error: SyntaxError"), std::string::npos) << dom.substr(0, 3000);
  EXPECT_EQ(dom.find("id=\"replay-errors\" role=\"alert\" hidden"), std::string::npos) << "the error box is hidden";
}

TEST_F(ReplayInBrowser, AScreenshotOfThePlayingPageIsAFullSizedPicture) {
  const fs::path png = path("replay.png");
  chromium("#autoplay", "--window-size=1280,900 --screenshot=" + quoted(png.string()));
  ASSERT_TRUE(fs::exists(png)) << read_text(path("chromium.err"));
  const std::string bytes = read_text(png);
  ASSERT_GT(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  // IHDR: width and height, big-endian, at bytes 16..23.
  const auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned>(static_cast<unsigned char>(bytes[at])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 2])) << 8) |
           static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 3]));
  };
  EXPECT_EQ(be32(16), 1280u);
  EXPECT_EQ(be32(20), 900u);
  // A blank 1280 x 900 page compresses to a few kB; the map with its labels does not.
  EXPECT_GT(bytes.size(), 50'000u);
}

}  // namespace
