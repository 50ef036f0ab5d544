// The progress line on a terminal (cli/progress.cpp): within the terminal's width, news whole
// where it fits, and never cut mid-word ("(20)^12 at)" was the last 40 characters' end).
#define BOOST_TEST_MODULE progress
#include <boost/test/unit_test.hpp>

#include "progress.hpp"

using namespace stickslip::cli;

BOOST_AUTO_TEST_CASE(status_lines_fit_the_terminal_and_keep_words_whole) {
  const std::string news = "(20)^12 on [3.1415926, 3.3] (branch 12 of 30), following (201)^3 at omega = 3.2";
  for (std::size_t columns : {40u, 50u, 80u, 100u, 200u}) {
    const std::string line = status_line("atlas", 0.5, "50%", news, columns);
    BOOST_TEST(line.size() < columns, columns << ": " << line);
    const std::size_t at = line.find("% ") + 2;
    const std::string shown = line.substr(at);
    if (shown == news) continue;
    BOOST_TEST(shown.size() >= 4u);
    BOOST_TEST(shown.substr(shown.size() - 4) == " ...", columns << ": " << line);
    const std::string kept = shown.substr(0, shown.size() - 4);
    // What is kept is the news up to a space (a whole word), not part of one.
    BOOST_TEST(news.rfind(kept, 0) == 0u, columns << ": " << line);
    BOOST_TEST((kept.empty() || news[kept.size()] == ' '), columns << ": " << line);
  }
  // Wide enough, the whole news is shown, with the full bar.
  const std::string wide = status_line("atlas", 1.0, "100%", news, 200);
  BOOST_TEST(wide.find(news) != std::string::npos);
  BOOST_TEST(wide.find("[" + std::string(30, '#') + "]") != std::string::npos);
}
