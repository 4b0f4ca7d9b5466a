/**
 * @file
 * Reading, printing and writing the parameters, and checking them: the
 * parameter file (or JSON) and `--set` read through deal.II's
 * ParameterHandler into the structs that Parameters::declare() bound to
 * its entries (each subsection's struct declares and checks its own, in
 * its group's source), with every error one line naming the parameter and
 * where it was set. deal.II's error texts are read by
 * read_parse_failure() alone.
 */

#include <ldemfem/core/parameter_entries.h>
#include <ldemfem/core/parameter_file_errors.h>
#include <ldemfem/core/parameters.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/patterns.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

namespace ldemfem
{
  namespace
  {
    using dealii::ParameterHandler;

    std::string
    trim(const std::string &s)
    {
      const auto begin = s.find_first_not_of(" \t\r\n");
      if (begin == std::string::npos)
        return "";
      const auto end = s.find_last_not_of(" \t\r\n");
      return s.substr(begin, end - begin + 1);
    }

    std::string
    lower(std::string s)
    {
      std::transform(s.begin(),
                     s.end(),
                     s.begin(),
                     [](unsigned char c) { return std::tolower(c); });
      return s;
    }

    /// Levenshtein distance, for "did you mean" hints.
    std::size_t
    edit_distance(const std::string &a, const std::string &b)
    {
      std::vector<std::size_t> row(b.size() + 1);
      for (std::size_t j = 0; j <= b.size(); ++j)
        row[j] = j;
      for (std::size_t i = 1; i <= a.size(); ++i)
      {
        std::size_t diagonal = row[0];
        row[0]               = i;
        for (std::size_t j = 1; j <= b.size(); ++j)
        {
          const std::size_t above = row[j];
          row[j]                  = std::min({row[j] + 1,
                                              row[j - 1] + 1,
                                              diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
          diagonal                = above;
        }
      }
      return row[b.size()];
    }

    /// The subsection path in force just before line @p line of the
    /// parameter text @p content.
    std::vector<std::string>
    subsection_path_at(const std::string &content, const int line)
    {
      std::vector<std::string> path;
      std::istringstream       in(content);
      std::string              text;
      for (int n = 1; n < line && std::getline(in, text); ++n)
      {
        text                        = trim(text.substr(0, text.find('#')));
        const std::string lowercase = lower(text);
        if (lowercase.rfind("subsection ", 0) == 0)
          path.push_back(trim(text.substr(11)));
        else if (lowercase == "end" && !path.empty())
          path.pop_back();
      }
      return path;
    }

    std::string
    join_path(const std::vector<std::string> &path, const std::string &name)
    {
      std::string s;
      for (const auto &p : path)
        s += p + "/";
      return s + name;
    }

    /// Where each parameter was last set: "Subsection/Name" -> "FILE:LINE"
    /// or "--set \"...\"".
    using Origins = std::map<std::string, std::string>;

    /// Record the line of every `set` statement of the .prm file @p file.
    void
    record_origins(const std::string &file, Origins &origins)
    {
      std::vector<std::string> path;
      std::ifstream            in(file);
      std::string              text;
      for (int line = 1; std::getline(in, text); ++line)
      {
        text                        = trim(text.substr(0, text.find('#')));
        const std::string lowercase = lower(text);
        if (lowercase.rfind("subsection ", 0) == 0)
          path.push_back(trim(text.substr(11)));
        else if (lowercase == "end" && !path.empty())
          path.pop_back();
        else if (lowercase.rfind("set ", 0) == 0
                 && text.find('=') != std::string::npos)
          origins[join_path(path, trim(text.substr(4, text.find('=') - 4)))]
            = file + ":" + std::to_string(line);
      }
    }

    /// " (did you mean "X"?)" for the declared name closest to @p name.
    std::string
    suggestion(const std::vector<ParameterEntry> &entries,
               const std::string                 &name)
    {
      std::string best;
      std::size_t best_distance = std::numeric_limits<std::size_t>::max();
      for (const auto &entry : entries)
      {
        const std::string full     = entry.full_name();
        std::size_t       distance = edit_distance(lower(full), lower(name));
        // The right name in the wrong subsection.
        if (lower(entry.name) == lower(name.substr(name.rfind('/') + 1)))
          distance = std::min<std::size_t>(distance, 1);
        if (distance < best_distance)
        {
          best_distance = distance;
          best          = full;
        }
      }
      if (best.empty() || best_distance > 3)
        return "";
      return " (did you mean \"" + best + "\"?)";
    }

    /**
     * Parse @p content, in the format of @p extension (".json", ".xml", else
     * .prm), into @p prm_handler; turn deal.II's exceptions
     * (read_parse_failure()) into one InputError "NAME:LINE: message"
     * naming the parameter, @p name being where the text came from.
     */
    void
    parse_text(ParameterHandler                  &prm_handler,
               const std::vector<ParameterEntry> &entries,
               const std::string                 &content,
               const std::string                 &name,
               const std::string                 &extension)
    {
      std::istringstream in(content);
      try
      {
        if (extension == ".json")
          prm_handler.parse_input_from_json(in);
        else if (extension == ".xml")
          prm_handler.parse_input_from_xml(in);
        else
          prm_handler.parse_input(in, name);
      }
      catch (const std::exception &e)
      {
        using Kind                 = ParseFailure::Kind;
        const ParseFailure failure = read_parse_failure(e);
        const std::string  where
          = name + ":" + std::to_string(failure.line) + ": ";
        const auto entry = [&] {
          return join_path(subsection_path_at(content, failure.line),
                           failure.name);
        };
        switch (failure.kind)
        {
          case Kind::invalid_value:
            throw InputError(where + entry() + " = " + failure.value
                             + " does not match the pattern "
                             + failure.pattern);
          case Kind::undeclared_entry:
            throw InputError(where + "unknown parameter \"" + entry() + "\""
                             + suggestion(entries, entry()));
          case Kind::undeclared_subsection:
            throw InputError(where + "unknown subsection \"" + entry() + "\"");
          case Kind::bad_line:
            throw InputError(where + failure.message);
          case Kind::other:
            break;
        }
        throw InputError(name + ": " + failure.message);
      }
    }

    /// Parse the parameter file @p file (parse_text()), or say why it
    /// cannot be read.
    void
    parse_file(ParameterHandler                  &prm_handler,
               const std::vector<ParameterEntry> &entries,
               const std::string                 &file)
    {
      namespace fs = std::filesystem;
      std::error_code error;
      if (!fs::exists(file, error))
        throw InputError("parameter file \"" + file + "\" does not exist");
      if (fs::is_directory(file, error))
        throw InputError("parameter file \"" + file + "\" is a directory");
      std::ifstream in(file);
      if (!in)
        throw InputError("parameter file \"" + file + "\" cannot be read");
      std::ostringstream content;
      content << in.rdbuf();
      parse_text(prm_handler,
                 entries,
                 content.str(),
                 file,
                 lower(fs::path(file).extension()));
    }

    /// Apply one "Subsection/Name=value" of `--set`; return
    /// "Subsection/Name". An error begins with `--set "assignment": ` if
    /// @p from_command_line, else with nothing (the caller says where the
    /// assignment came from).
    std::string
    apply_override(ParameterHandler                  &prm_handler,
                   const std::vector<ParameterEntry> &entries,
                   const std::string                 &assignment,
                   const bool                         from_command_line = true)
    {
      const std::string where
        = from_command_line ? "--set \"" + assignment + "\": " : "";
      const auto equal = assignment.find('=');
      if (equal == std::string::npos)
        throw InputError(where + "expected \"Subsection/Name=value\"");
      const std::string value = trim(assignment.substr(equal + 1));

      // The name, with blanks around each '/' removed.
      std::vector<std::string> path;
      {
        std::string key   = assignment.substr(0, equal);
        std::size_t start = 0, slash;
        while ((slash = key.find('/', start)) != std::string::npos)
        {
          path.push_back(trim(key.substr(start, slash - start)));
          start = slash + 1;
        }
        path.push_back(trim(key.substr(start)));
      }
      const std::string name = path.back();
      path.pop_back();
      const std::string full_name = join_path(path, name);

      const auto entry = std::find_if(entries.begin(),
                                      entries.end(),
                                      [&](const ParameterEntry &e) {
                                        return e.path == path && e.name == name;
                                      });
      if (entry == entries.end())
        throw InputError(where + "unknown parameter \"" + full_name + "\""
                         + suggestion(entries, full_name));

      for (const auto &subsection : path)
        prm_handler.enter_subsection(subsection);
      try
      {
        prm_handler.set(name, value);
      }
      catch (const ParameterHandler::ExcValueDoesNotMatchPattern &)
      {
        for (std::size_t i = 0; i < path.size(); ++i)
          prm_handler.leave_subsection();
        throw InputError(where + full_name + " = " + value
                         + " does not match the pattern " + entry->pattern);
      }
      catch (...)
      {
        for (std::size_t i = 0; i < path.size(); ++i)
          prm_handler.leave_subsection();
        throw;
      }
      for (std::size_t i = 0; i < path.size(); ++i)
        prm_handler.leave_subsection();
      return full_name;
    }

  } // namespace

  void
  Parameters::declare(ParameterDeclarer &d)
  {
    const dealii::Patterns::Integer  count(0);
    const dealii::Patterns::Anything text;
    d.add("Output directory",
          output_directory,
          text,
          "[path] Directory the run writes its files into (created if "
          "missing; relative to the working directory).");
    d.add("Random seed",
          random_seed,
          count,
          "[-] Seed of the random field of bar fracture energies; the same "
          "seed gives the same run. A study uses Random seed, Random seed "
          "+ 1, ... for its realizations.");

    material.declare(d);
    lattice.declare(d);
    specimen.declare(d);
    loading.declare(d);
    grips.declare(d);
    time_integration.declare(d);
    coupling.declare(d);
    study.declare(d);
    output.declare(d);
  }

  void
  Parameters::check(const ParameterChecks &c) const
  {
    if (output_directory.empty())
      c.fail(output_directory, c.name(output_directory) + " is empty");
    material.check(*this, c);
    lattice.check(*this, c);
    specimen.check(*this, c);
    loading.check(*this, c);
    grips.check(*this, c);
    time_integration.check(*this, c);
    coupling.check(*this, c);
    study.check(*this, c);
    output.check(*this, c);
  }

  void
  check_parameters(const Parameters &prm)
  {
    // Declared with the defaults (valid for the patterns), then given the
    // values of prm: the fields keep the addresses the entries know.
    Parameters        p;
    ParameterHandler  prm_handler;
    ParameterDeclarer declarer(prm_handler);
    p.declare(declarer);
    p = prm;
    p.check(ParameterChecks(declarer.entries()));
  }

  std::string
  one_line(const std::string &message)
  {
    std::string out;
    bool        blank = false;
    for (const char c : message)
      if (std::isspace(static_cast<unsigned char>(c)))
        blank = true;
      else
      {
        if (blank && !out.empty())
          out += ' ';
        out += c;
        blank = false;
      }
    return out;
  }

  Parameters
  read_parameters(const std::string              &file,
                  const std::vector<std::string> &overrides)
  {
    Parameters        prm;
    ParameterHandler  prm_handler;
    ParameterDeclarer declarer(prm_handler);
    prm.declare(declarer);

    Origins origins;
    if (!file.empty())
    {
      parse_file(prm_handler, declarer.entries(), file);
      record_origins(file, origins);
    }
    for (const auto &assignment : overrides)
    {
      const std::string name
        = apply_override(prm_handler, declarer.entries(), assignment);
      origins[name] = "--set \"" + assignment + "\"";
    }

    // Say where the value at fault was set, if it was.
    try
    {
      prm.check(ParameterChecks(declarer.entries()));
    }
    catch (const ParameterError &e)
    {
      const auto origin = origins.find(e.parameter);
      if (origin != origins.end())
        throw InputError(origin->second + ": " + e.what());
      throw;
    }
    return prm;
  }

  Parameters
  read_parameters_text(const std::string              &text,
                       const std::string              &name,
                       const std::vector<std::string> &overrides)
  {
    Parameters        prm;
    ParameterHandler  prm_handler;
    ParameterDeclarer declarer(prm_handler);
    prm.declare(declarer);
    parse_text(prm_handler, declarer.entries(), text, name, ".prm");
    for (const auto &assignment : overrides)
      apply_override(prm_handler, declarer.entries(), assignment, false);
    try
    {
      prm.check(ParameterChecks(declarer.entries()));
    }
    catch (const ParameterError &e)
    {
      throw InputError(name + ": " + e.what());
    }
    return prm;
  }

  void
  print_parameters(std::ostream &out)
  {
    Parameters        prm;
    ParameterHandler  prm_handler;
    ParameterDeclarer declarer(prm_handler);
    prm.declare(declarer);
    prm_handler.print_parameters(out,
                                 ParameterHandler::PRM
                                   | ParameterHandler::KeepDeclarationOrder);
  }

  namespace
  {
    /// The values of @p prm in .prm form, in ParameterHandler's output
    /// @p style.
    void
    print_values(const Parameters                   &prm,
                 std::ostream                       &out,
                 const ParameterHandler::OutputStyle style)
    {
      // The values of prm, as text.
      Parameters        values = prm;
      ParameterHandler  values_handler;
      ParameterDeclarer values_declarer(values_handler);
      values.declare(values_declarer);

      // Declared with the defaults, then set to those values, so that the
      // output shows the defaults where a value differs.
      Parameters        defaults;
      ParameterHandler  prm_handler;
      ParameterDeclarer declarer(prm_handler);
      defaults.declare(declarer);
      for (const auto &entry : values_declarer.entries())
      {
        for (const auto &subsection : entry.path)
          prm_handler.enter_subsection(subsection);
        prm_handler.set(entry.name, entry.value);
        for (std::size_t i = 0; i < entry.path.size(); ++i)
          prm_handler.leave_subsection();
      }
      prm_handler.print_parameters(out,
                                   style
                                     | ParameterHandler::KeepDeclarationOrder);
    }
  } // namespace

  void
  write_parameters(const Parameters &prm, std::ostream &out)
  {
    print_values(prm, out, ParameterHandler::PRM);
  }

  std::string
  model_identity(const Parameters &prm)
  {
    Parameters p                      = prm;
    p.output_directory                = Parameters().output_directory;
    p.study                           = StudyParameters();
    const unsigned int curve_interval = p.output.curve_interval;
    p.output                          = OutputParameters();
    p.output.curve_interval           = curve_interval;
    // Without coupling its entries do nothing: a full-lattice run made when
    // `Far field law` defaulted to elastic is the same model.
    if (!p.coupling.enabled)
      p.coupling = CouplingParameters();
    // Values only: no documentation and no defaults, which a later version
    // may word or set otherwise without changing the model.
    std::ostringstream out;
    print_values(p, out, ParameterHandler::ShortPRM);
    return out.str();
  }
} // namespace ldemfem
