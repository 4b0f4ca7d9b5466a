/**
 * @file
 * read_parse_failure() (core/parameter_file_errors.h) against the exceptions
 * deal.II's ParameterHandler really throws, in each of the wordings it knows:
 * a value that does not match its pattern, an undeclared entry, an
 * undeclared subsection, another bad line; anything else is passed on whole.
 * Expected values are those of the parameter text parsed here (its line
 * numbers, names and values) and the pattern's own description. If deal.II
 * words an exception differently, the failure comes back as Kind::other and
 * these tests fail: then read_parse_failure() needs the new wording.
 */

#include <ldemfem/core/parameter_file_errors.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/patterns.h>

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>

namespace
{
  using ldemfem::ParseFailure;
  using Kind = ParseFailure::Kind;

  /// The failure of parsing @p text (as the file "input.prm") against one
  /// declared entry, `Material/Density` (a non-negative real).
  ParseFailure
  failure_of(const std::string &text)
  {
    dealii::ParameterHandler prm;
    prm.enter_subsection("Material");
    prm.declare_entry("Density", "2700", dealii::Patterns::Double(0.0));
    prm.leave_subsection();
    std::istringstream in(text);
    try
    {
      prm.parse_input(in, "input.prm");
    }
    catch (const std::exception &e)
    {
      return ldemfem::read_parse_failure(e);
    }
    ADD_FAILURE() << "no exception for:\n" << text;
    return {};
  }
} // namespace

TEST(ParameterFileErrors, ValueThatDoesNotMatchItsPattern)
{
  const ParseFailure f = failure_of(
    "# comment\nsubsection Material\n  set Density = heavy\nend\n");
  EXPECT_EQ(f.kind, Kind::invalid_value) << f.message;
  EXPECT_EQ(f.line, 3);
  EXPECT_EQ(f.name, "Density");
  EXPECT_EQ(f.value, "heavy");
  EXPECT_EQ(f.pattern, dealii::Patterns::Double(0.0).description());
}

TEST(ParameterFileErrors, UndeclaredEntry)
{
  const ParseFailure f
    = failure_of("subsection Material\n  set Densty = 2700\nend\n");
  EXPECT_EQ(f.kind, Kind::undeclared_entry) << f.message;
  EXPECT_EQ(f.line, 2);
  EXPECT_EQ(f.name, "Densty");
}

TEST(ParameterFileErrors, UndeclaredSubsection)
{
  const ParseFailure f
    = failure_of("\nsubsection Materials\n  set Density = 2700\nend\n");
  EXPECT_EQ(f.kind, Kind::undeclared_subsection) << f.message;
  EXPECT_EQ(f.line, 2);
  EXPECT_EQ(f.name, "Materials");
}

TEST(ParameterFileErrors, OtherBadLine)
{
  const ParseFailure f
    = failure_of("subsection Material\n  set Density 2700\nend\n");
  EXPECT_EQ(f.kind, Kind::bad_line) << f.message;
  EXPECT_EQ(f.line, 2);
  EXPECT_EQ(f.message, "Invalid format of 'set' or 'SET' statement.");
}

TEST(ParameterFileErrors, AnythingElseIsPassedOnWhole)
{
  // deal.II's own, without a line: the text on one line.
  const ParseFailure f = failure_of("subsection Material\n  set Density = 1\n");
  EXPECT_EQ(f.kind, Kind::other);
  EXPECT_EQ(f.line, 0);
  EXPECT_NE(f.message.find("unequal numbers of 'subsection' and 'end'"),
            std::string::npos)
    << f.message;
  EXPECT_EQ(f.message.find('\n'), std::string::npos) << f.message;

  // Not deal.II's: its what(), on one line.
  const ParseFailure g
    = ldemfem::read_parse_failure(std::runtime_error("no\n  such   file"));
  EXPECT_EQ(g.kind, Kind::other);
  EXPECT_EQ(g.message, "no such file");
}
