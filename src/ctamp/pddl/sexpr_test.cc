#include "ctamp/pddl/sexpr.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "ctamp/common/error.h"

namespace ctamp::pddl {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string ErrorOf(const std::string& text) {
  try {
    (void)ReadSExprs(text, "f.pddl");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SExprTest, EveryTokenKeepsItsLineAndColumn) {
  const std::vector<SExpr> top = ReadSExprs("(a  b\n\t(c d))\n  e", "f.pddl");
  ASSERT_EQ(top.size(), 2u);
  const SExpr& list = top[0];
  EXPECT_TRUE(list.is_list);
  EXPECT_EQ(list.line, 1);
  EXPECT_EQ(list.column, 1);
  ASSERT_EQ(list.items.size(), 3u);
  EXPECT_EQ(list.items[1].atom, "b");
  EXPECT_EQ(list.items[1].column, 5);
  const SExpr& inner = list.items[2];
  EXPECT_EQ(inner.line, 2);
  EXPECT_EQ(inner.column, 2);  // a tab is one column
  EXPECT_EQ(inner.items[1].atom, "d");
  EXPECT_EQ(inner.items[1].column, 5);
  EXPECT_FALSE(top[1].is_list);
  EXPECT_EQ(top[1].atom, "e");
  EXPECT_EQ(top[1].line, 3);
  EXPECT_EQ(top[1].column, 3);
}

TEST(SExprTest, LowerCasesNamesAndSkipsComments) {
  const std::vector<SExpr> top =
      ReadSExprs("; a comment (with a paren\n(Pick-Up ?X) ; trailing )\r\n(:Goal)", "f.pddl");
  ASSERT_EQ(top.size(), 2u);
  EXPECT_EQ(ToString(top[0]), "(pick-up ?x)");
  EXPECT_EQ(top[0].line, 2);
  EXPECT_EQ(ToString(top[1]), "(:goal)");
  EXPECT_EQ(top[1].line, 3);
}

TEST(SExprTest, NamesEndAtParenthesesAndComments) {
  const std::vector<SExpr> top = ReadSExprs("(a(b)c;d\n)", "f.pddl");
  ASSERT_EQ(top.size(), 1u);
  EXPECT_EQ(ToString(top[0]), "(a (b) c)");
}

TEST(SExprTest, UnclosedParenthesisIsReportedWhereItOpened) {
  EXPECT_EQ(ErrorOf("(define (domain d)\n  (:predicates (p ?x)\n  (:action a))\n"),
            "f.pddl:1: column 1: '(' opened here is never closed (the file ends at line 4)");
  // In an indented file, a list still open when a later line starts left of it is named too.
  EXPECT_EQ(ErrorOf("(define (domain d)\n"
                    "  (:action a\n"
                    "    :precondition (and (p)\n"
                    "    :effect (q)))\n"),
            "f.pddl:1: column 1: '(' opened here is never closed (the file ends at line 5); "
            "perhaps the '(' at line 3, column 19 lacks its ')': line 4 starts left of it");
  // Not for lines that start with ')' or continue to the right, nor for top-level lists.
  EXPECT_EQ(ErrorOf("(a (b\n      c\n   )\n(d\n"),
            "f.pddl:4: column 1: '(' opened here is never closed (the file ends at line 5)");
  // The innermost list still open is the one named.
  EXPECT_THAT(ErrorOf("(a)\n(b\n  (c d"), StartsWith("f.pddl:3: column 3: '(' opened here"));
}

TEST(SExprTest, UnexpectedCloseIsReportedAtIt) {
  EXPECT_EQ(ErrorOf("(a b)\n  c)"), "f.pddl:2: column 4: unexpected ')': it closes nothing");
}

TEST(SExprTest, DeepNestingIsAnErrorNotACrash) {
  const std::string deep(kMaxNesting + 1, '(');
  EXPECT_EQ(ErrorOf(deep), "f.pddl:1: column " + std::to_string(kMaxNesting + 1) +
                               ": lists nested deeper than " + std::to_string(kMaxNesting));
  const std::string fine = std::string(kMaxNesting, '(') + std::string(kMaxNesting, ')');
  EXPECT_EQ(ReadSExprs(fine, "f.pddl").size(), 1u);
}

TEST(SExprTest, EmptyAndBlankTextsHoldNothing) {
  EXPECT_TRUE(ReadSExprs("", "f.pddl").empty());
  EXPECT_TRUE(ReadSExprs(" \n\t; only a comment", "f.pddl").empty());
  EXPECT_THAT(ErrorOf(")"), HasSubstr("column 1: unexpected ')'"));
}

}  // namespace
}  // namespace ctamp::pddl
