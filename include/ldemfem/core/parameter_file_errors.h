#ifndef ldemfem_core_parameter_file_errors_h
#define ldemfem_core_parameter_file_errors_h

#include <exception>
#include <string>

/**
 * @file
 * What deal.II's ParameterHandler says when it cannot parse a parameter
 * file, taken apart: the one place that reads the text of its exceptions,
 * in deal.II 9.4's wording (tests/dealii/parameter_file_errors_test.cc fails
 * if that wording changes). No deal.II in this header.
 */

namespace ldemfem
{
  /// A failure to parse a parameter file, as ParameterHandler reported it.
  struct ParseFailure
  {
    /// Which failure.
    enum class Kind
    {
      /// A value that does not match its entry's pattern
      /// (ParameterHandler::ExcInvalidEntryForPattern).
      invalid_value,
      /// A `set` of an entry that was not declared
      /// (ParameterHandler::ExcCannotParseLine).
      undeclared_entry,
      /// A subsection that was not declared
      /// (ParameterHandler::ExcNoSubsection).
      undeclared_subsection,
      /// A line that cannot be parsed for another reason
      /// (ParameterHandler::ExcCannotParseLine): #message says why.
      bad_line,
      /// Any other exception, or one of the above in a wording not known
      /// here: #message is its whole text.
      other
    };
    Kind kind = Kind::other;
    /// The line of the file (from 1); 0 for Kind::other.
    int line = 0;
    /// The entry's name (invalid_value, undeclared_entry) or the
    /// subsection's (undeclared_subsection), as in the file, without the
    /// subsections around it.
    std::string name;
    /// The value (invalid_value).
    std::string value;
    /// The description of the entry's pattern (invalid_value).
    std::string pattern;
    /// What is wrong, on one line (bad_line, other).
    std::string message;
  };

  /// @p e, thrown by ParameterHandler::parse_input() (or its JSON and XML
  /// forms), taken apart.
  ParseFailure read_parse_failure(const std::exception &e);
} // namespace ldemfem

#endif
