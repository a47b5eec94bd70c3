// sequencer/sexpr: atoms, lists, comments, strings, and errors that say where.

#include "sequencer/sexpr.hpp"

#include <gtest/gtest.h>

namespace fovea::seq {
namespace {

TEST(SExpr, ReadsFigure19) {
  const SExpr e = read_one(R"((define-rap (goto-object ?objectid)
  ; the paper's figure 19
  (method (context (object ?type ?objectid ?color ?d))
    (task-net (sequence (t1 (follow-object ?objectid))
                        (t2 (search-object ?type ?color => ?object))
                        (t3 (move-to-object-blind ?object ?d))))))
)",
                           "fig19.rap");
  EXPECT_EQ(e.head(), "define-rap");
  ASSERT_EQ(e.size(), 3u);
  EXPECT_TRUE(e[1][1].is_variable());
  const SExpr& t2 = e[2][2][1][2];
  EXPECT_EQ(t2.head(), "t2");
  EXPECT_TRUE(t2[1][3].is_symbol("=>"));
  EXPECT_EQ(t2.where.line, 5);
  EXPECT_EQ(t2.where.column, 25);
  EXPECT_EQ(t2.where.file, "fig19.rap");
}

TEST(SExpr, AtomsAreNumbersOnlyWhenTheyReadCompletely) {
  const SExpr e = read_one("(42 -7 +3 2.5 1e3 1st - +x :strips \"a \\\"b\\\"\")");
  ASSERT_EQ(e.size(), 10u);
  EXPECT_EQ(e[0].kind, SExpr::Kind::integer);
  EXPECT_EQ(e[0].integer, 42);
  EXPECT_EQ(e[1].integer, -7);
  EXPECT_EQ(e[2].integer, 3);
  EXPECT_EQ(e[3].kind, SExpr::Kind::real);
  EXPECT_DOUBLE_EQ(e[4].real, 1000);
  EXPECT_TRUE(e[5].is_symbol("1st"));
  EXPECT_TRUE(e[6].is_symbol("-"));
  EXPECT_TRUE(e[7].is_symbol("+x"));
  EXPECT_TRUE(e[8].is_symbol(":strips"));
  EXPECT_EQ(e[9].kind, SExpr::Kind::string);
  EXPECT_EQ(e[9].text, "a \"b\"");
}

TEST(SExpr, PrintsBackWhatItRead) {
  const std::string text = "(a (b \"c d\" 1) () ?x)";
  EXPECT_EQ(read_one(text).str(), text);
}

void expect_error(const std::string& text, int line, int column, const std::string& words) {
  try {
    read_all(text, "t.rap");
    FAIL() << "no error for " << text;
  } catch (const SyntaxError& e) {
    EXPECT_EQ(e.where().line, line) << e.what();
    EXPECT_EQ(e.where().column, column) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("t.rap:", 0), 0u) << e.what();
  }
}

TEST(SExpr, ErrorsSayWhereAndWhat) {
  expect_error("(a\n  (b c)", 1, 1, "never closed");
  expect_error("(a b))", 1, 6, "unexpected ')'");
  expect_error("(a\n \"open", 2, 2, "string is never closed");
  expect_error("(a \"x\\q\")", 1, 7, "unknown escape");
  expect_error(std::string(300, '(') + std::string(300, ')'), 1, 257, "nested deeper");
}

TEST(SExpr, ReadOneWantsExactlyOne) {
  EXPECT_THROW(read_one("  ; nothing\n"), SyntaxError);
  try {
    read_one("(a)\n(b)");
    FAIL();
  } catch (const SyntaxError& e) {
    EXPECT_EQ(e.where().line, 2);
  }
  EXPECT_THROW(read_file("/nonexistent/x.rap"), SyntaxError);
}

}  // namespace
}  // namespace fovea::seq
