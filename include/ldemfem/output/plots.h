#ifndef ldemfem_output_plots_h
#define ldemfem_output_plots_h

#include <string>
#include <vector>

namespace ldemfem
{
  namespace output
  {
    /**
     * The path of the plotting script @p name (e.g. "plot_run.py"), looked
     * for in `$LDEMFEM_SCRIPT_DIR`, then `<executable
     * dir>/../share/ldemfem/scripts` (an installed tree), then the source
     * tree's `scripts/` (its path is fixed at build time: compile definition
     * LDEMFEM_SCRIPT_DIR). Empty if none exists.
     */
    std::string find_script(const std::string &name);

    /**
     * Run the plotting script @p name with @p args under the Python
     * interpreter `$LDEMFEM_PYTHON`, else the one found at build time
     * (compile definition LDEMFEM_PYTHON, the first python3 that imports
     * matplotlib), else `python3` from the PATH. Waits for it.
     *
     * Returns true if the script succeeded. Otherwise prints one line
     * "ldemfem: notice: ..." (unless @p quiet) saying why there are no
     * plots (no script, no python3, no matplotlib: the script exits with
     * status 3, or the script failed) and returns false; the run goes on.
     */
    bool run_plot_script(const std::string              &name,
                         const std::vector<std::string> &args,
                         const bool                      quiet);
  } // namespace output
} // namespace ldemfem

#endif
