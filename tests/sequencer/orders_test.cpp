// sequencer/orders: the four sentences (and close variants) become agenda entries;
// malformed orders get errors that say what was expected at which word.

#include "sequencer/orders.hpp"

#include <gtest/gtest.h>

#include "sequencer/agenda.hpp"
#include "sequencer_test_support.hpp"

namespace fovea::seq {
namespace {

std::string entry(const std::string& text) { return parse_order(text).entry.str(); }

TEST(Orders, TheFourSentences) {
  EXPECT_EQ(entry("bring all blue cylinders from stock 1 to stock 2"), "(bring all cylinder blue stock-1 stock-2)");
  EXPECT_EQ(entry("search red balls"), "(search-objects all ball red)");
  EXPECT_EQ(entry("clean up"), "(clean-up here)");
  EXPECT_EQ(entry("follow me"), "(follow-me)");
  EXPECT_EQ(parse_order("follow me").verb, "follow");
}

TEST(Orders, CloseVariants) {
  EXPECT_EQ(entry("Bring two blue cylinders from stock one to stock 2."), "(bring 2 cylinder blue stock-1 stock-2)");
  EXPECT_EQ(entry("bring 3 boxes from table 4 to shelf twelve"), "(bring 3 box any table-4 shelf-12)");
  EXPECT_EQ(entry("please bring the red ball from stock 1 to table 2"), "(bring 1 ball red stock-1 table-2)");
  EXPECT_EQ(entry("bring a cylinder from stock 2 to stock 1"), "(bring 1 cylinder any stock-2 stock-1)");
  EXPECT_EQ(entry("search for a red ball"), "(search-objects 1 ball red)");
  EXPECT_EQ(entry("find 2 green cubes"), "(search-objects 2 cube green)");
  EXPECT_EQ(entry("clean up the table 3"), "(clean-up table-3)");
  EXPECT_EQ(entry("clean up stock 1!"), "(clean-up stock-1)");
  EXPECT_EQ(entry("FOLLOW ME!"), "(follow-me)");
}

struct Malformed {
  const char* text;
  int word;
  const char* message;
};

TEST(Orders, MalformedOrdersSayWhatWasExpected) {
  const Malformed cases[] = {
      {"", 0, "the order ends: expected an order: bring ..., search ..., clean up, or follow me"},
      {"fetch the ball", 1, "word 1 \"fetch\": expected an order: bring, search, find, clean up or follow me"},
      {"bring all blue", 0,
       "the order ends after \"blue\": expected an object type (ball, cylinder, box, cube, bottle)"},
      {"bring all purple cylinders from stock 1 to stock 2", 3,
       "word 3 \"purple\": expected a colour (red, green, blue, yellow, orange, white, black) or an object type (ball, "
       "cylinder, box, cube, bottle)"},
      {"bring all blue cylinders to stock 2", 5, "word 5 \"to\": expected \"from\" and the place to take them from"},
      {"bring all blue cylinders from stock to stock 2", 7,
       "word 7 \"to\": expected the number of the stock, e.g. stock 1"},
      {"bring all blue cylinders from kitchen 1 to stock 2", 6,
       "word 6 \"kitchen\": expected a place (stock, table, shelf)"},
      {"bring all blue cylinders from stock 1 to stock 2 now", 11, "word 11 \"now\": expected the end of the order"},
      {"bring 0 balls from stock 1 to stock 2", 2, "word 2 \"0\": expected a number of objects from 1 up"},
      {"search", 0,
       "the order ends after \"search\": expected a colour (red, green, blue, yellow, orange, white, black) or an "
       "object type (ball, cylinder, box, cube, bottle)"},
      {"clean the floor", 2, "word 2 \"the\": expected \"up\" (clean up)"},
      {"follow him", 2, "word 2 \"him\": expected \"me\" (follow me)"},
  };
  for (const Malformed& c : cases) {
    try {
      parse_order(c.text);
      ADD_FAILURE() << "no error for \"" << c.text << "\"";
    } catch (const OrderError& e) {
      EXPECT_EQ(e.word(), c.word) << c.text;
      EXPECT_EQ(std::string(e.what()), c.message) << c.text;
    }
  }
}

}  // namespace
}  // namespace fovea::seq

namespace fovea::seq {
namespace {

// The entries of the four sentences are calls of the RAPs in graphs/tasknets/orders.rap.
TEST(Orders, EntriesCallTheRapsOfTheOrdersFile) {
  TaskNetLibrary lib;
  lib.load_file(FOVEA_SOURCE_DIR "/graphs/tasknets/orders.rap", test::repository_skills());
  KnowledgeBase kb;
  Agenda agenda(lib, test::repository_skills(), kb);
  for (const char* s :
       {"bring all blue cylinders from stock 1 to stock 2", "search red balls", "clean up", "follow me"})
    EXPECT_NO_THROW(agenda.add(parse_order(s).entry)) << s;
  EXPECT_EQ(test::commands_text(agenda.step(0)),
            "activate call=1 (goto-place stock-1)\n"
            "activate call=2 (fullsearch ((type ball) (color red)))\n"
            "activate call=3 (say \"Cleaning up.\")\n"
            "activate call=4 (say \"Please stand in front of me.\")\n");
  // A say step ends when the robot has said it (the base's hw.speech: speech.said).
  EXPECT_EQ(
      test::commands_text(agenda.step(1, {{"speech.said", {{"text", "Cleaning up."}}, "say", 3},
                                          {"speech.said", {{"text", "Please stand in front of me."}}, "say", 4}})),
      "deactivate call=3 say\n"
      "activate call=5 (fullsearch ((type any) (color any)))\n"
      "deactivate call=4 say\n"
      "activate call=6 (startup-person)\n");
}

}  // namespace
}  // namespace fovea::seq
