#include <ldemfem/output/plots.h>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

extern char **environ;

#ifndef LDEMFEM_SCRIPT_DIR
#define LDEMFEM_SCRIPT_DIR ""
#endif
#ifndef LDEMFEM_PYTHON
#define LDEMFEM_PYTHON ""
#endif

namespace ldemfem
{
  namespace output
  {
    namespace
    {
      std::string
      executable_directory()
      {
        std::error_code ec;
        const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
        return ec ? std::string() : exe.parent_path().string();
      }

      std::string
      python_interpreter()
      {
        if (const char *python = std::getenv("LDEMFEM_PYTHON"))
          if (*python)
            return python;
        if (std::string(LDEMFEM_PYTHON).size() > 0
            && std::filesystem::exists(LDEMFEM_PYTHON))
          return LDEMFEM_PYTHON;
        return "python3";
      }
    } // namespace

    std::string
    find_script(const std::string &name)
    {
      std::vector<std::string> directories;
      if (const char *dir = std::getenv("LDEMFEM_SCRIPT_DIR"))
        if (*dir)
          directories.emplace_back(dir);
      const std::string exe = executable_directory();
      if (!exe.empty())
        directories.push_back(exe + "/../share/ldemfem/scripts");
      directories.emplace_back(LDEMFEM_SCRIPT_DIR);
      for (const auto &dir : directories)
      {
        if (dir.empty())
          continue;
        const std::string path = dir + "/" + name;
        std::error_code   ec;
        if (std::filesystem::is_regular_file(path, ec))
          return path;
      }
      return "";
    }

    bool
    run_plot_script(const std::string              &name,
                    const std::vector<std::string> &args,
                    const bool                      quiet)
    {
      const auto notice = [&](const std::string &why)
      {
        if (!quiet)
        {
          std::fflush(stdout);
          std::printf("ldemfem: notice: no %s plots: %s\n",
                      name.c_str(),
                      why.c_str());
          std::fflush(stdout);
        }
        return false;
      };
      const std::string script = find_script(name);
      if (script.empty())
        return notice("script not found (set LDEMFEM_SCRIPT_DIR)");

      const std::string        python = python_interpreter();
      std::vector<std::string> words{python, script};
      words.insert(words.end(), args.begin(), args.end());
      std::vector<char *> argv;
      for (auto &w : words)
        argv.push_back(w.data());
      argv.push_back(nullptr);

      std::fflush(stdout);
      std::fflush(stderr);
      pid_t pid = 0;
      if (posix_spawnp(
            &pid, python.c_str(), nullptr, nullptr, argv.data(), environ)
          != 0)
        return notice(python + " not found");
      int status = 0;
      if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status))
        return notice(name + " did not finish");
      switch (WEXITSTATUS(status))
      {
        case 0:
          return true;
        case 3:
          return notice(python
                        + " has no matplotlib/numpy (Debian: "
                          "python3-matplotlib)");
        case 127:
          return notice(python + " not found");
        default:
          return notice(name + " failed with exit status "
                        + std::to_string(WEXITSTATUS(status)));
      }
    }
  } // namespace output
} // namespace ldemfem
