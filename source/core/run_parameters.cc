#include <ldemfem/core/parameter_entries.h>

#include <deal.II/base/utilities.h>

#include <cmath>

namespace ldemfem
{
  namespace Patterns = dealii::Patterns;

  void
  StudyParameters::declare(ParameterDeclarer &d)
  {
    const Patterns::Double  real;
    const Patterns::Double  non_negative(0.0);
    const Patterns::Integer count(0);
    d.enter("Study");
    d.add("Sizes",
          sizes,
          Patterns::List(real, 0, Patterns::List::max_int_value, ","),
          "[m] Comma-separated sizes b, each a square b x b specimen (a "
          "whole multiple of Lattice/Module size); empty: the single "
          "specimen of subsection Specimen.");
    d.add("Realizations",
          realizations,
          count,
          "[-] Number of realizations per size, with seeds Random seed, "
          "Random seed + 1, ...; >= 1.");
    d.add("Thickness",
          thickness,
          non_negative,
          "[m] Thickness (z) of every specimen of the study, a whole "
          "multiple of Lattice/Module size; 0: one module.");
    d.add("Slenderness",
          slenderness,
          non_negative,
          "[-] H / b of every specimen of Sizes: b wide, Slenderness x b "
          "high (a whole number of modules).");
    d.add("Vary",
          vary,
          Patterns::Anything(),
          "The entry (\"Subsection/Name\") that takes each of Values in "
          "turn: one variant per value, each with the whole series of Sizes "
          "x Realizations in its own directory, then bounds.csv (the s "
          "bounds of each variant); empty: one series.");
    d.add("Values",
          values,
          Patterns::Anything(),
          "The values of Vary, separated by ';' (e.g. \"true; false; "
          "lower\").");
    d.leave();
  }

  std::vector<std::string>
  StudyParameters::value_list() const
  {
    std::vector<std::string> list;
    for (const std::string &item :
         dealii::Utilities::split_string_list(values, ';'))
      if (!item.empty())
        list.push_back(item);
    return list;
  }

  void
  StudyParameters::check(const Parameters &prm, const ParameterChecks &c) const
  {
    const double &module_size = prm.lattice.module_size;
    for (const double b : sizes)
      c.require_modules(sizes, b, c.name(sizes) + " entry", module_size);
    if (thickness != 0.0)
      c.require_modules(thickness, module_size);
    if (realizations < 1)
      c.fail(realizations, c.name(realizations) + " = 0 must be at least 1");
    if (!(slenderness > 0))
      c.fail(slenderness, c.name(slenderness) + " must be positive");
    else
      for (const double b : sizes)
        c.require_modules(slenderness,
                          slenderness * b,
                          c.name(slenderness) + " x " + c.name(sizes)
                            + " entry",
                          module_size);
    const std::vector<std::string> list = value_list();
    if (vary.empty() != list.empty())
      c.fail(vary.empty() ? values : vary,
             vary.empty() ? c.name(values) + " needs " + c.name(vary)
                          : c.name(vary) + " = " + vary + " needs "
                              + c.name(values) + " (separated by ';')");
    if (vary.rfind("Study/", 0) == 0 && vary != "Study/Slenderness"
        && vary != "Study/Thickness")
      c.fail(vary,
             c.name(vary) + " = " + vary
               + ": of the study's own entries only Study/Slenderness and "
                 "Study/Thickness can be varied");
  }

  void
  OutputParameters::declare(ParameterDeclarer &d)
  {
    const Patterns::Double  non_negative(0.0);
    const Patterns::Integer count(0);
    const Patterns::Bool    boolean;
    d.enter("Output");
    d.add("Curve interval",
          curve_interval,
          count,
          "[steps] Steps between rows of curve.csv; 0: automatic (about "
          "2000 rows up to the peak).");
    d.add("Progress interval",
          progress_interval,
          non_negative,
          "[s] Wall time between progress reports (on a terminal one line "
          "updated in place; otherwise a plain line at most every "
          "max(30 s, Progress interval)).");
    d.add("Field interval",
          field_interval,
          non_negative,
          "[m] Displacement of the pulled grip between field outputs "
          "(fields/lattice-NNNNNN.vtu, listed in fields.pvd); the final "
          "state is always written. 0: automatic, a tenth of the expected "
          "displacement at failure; a value beyond the final displacement: "
          "the final state only.");
    d.add("Checkpoint interval",
          checkpoint_interval,
          count,
          "[steps] Steps between checkpoints (checkpoint-NNNNNNNNNN.h5, "
          "the last two are kept); 0: none by steps.");
    d.add("Checkpoint wall interval",
          checkpoint_wall_interval,
          non_negative,
          "[min] Wall time between checkpoints; 0: none by time.");
    d.add("Plots",
          plots,
          boolean,
          "[-] true: draw curve.png and damage.png after a run, and the "
          "figures of a study, with python3 and matplotlib (a one-line "
          "notice if they are missing).");
    d.add("Timing",
          timing,
          boolean,
          "[-] true: also write timing.csv, one row per row of curve.csv "
          "(step, wall seconds of the step loop so far, damaged and broken "
          "bars): the speed of each stretch of the run.");
    d.leave();
  }

  void
  OutputParameters::check(const Parameters &, const ParameterChecks &c) const
  {
    c.require_non_negative(progress_interval, "s");
    c.require_non_negative(field_interval, "m");
    c.require_non_negative(checkpoint_wall_interval, "min");
  }
} // namespace ldemfem
