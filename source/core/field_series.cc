#include <ldemfem/core/field_series.h>
#include <ldemfem/core/simulator.h>
#include <ldemfem/model/model.h>
#include <ldemfem/output/files.h>

#include <cmath>
#include <filesystem>

namespace ldemfem
{
  namespace fs = std::filesystem;

  FieldSeries::FieldSeries(const std::string &directory,
                           model::Model      &model,
                           const double       interval)
    : directory(directory)
    , model(model)
    , interval(interval)
    , root(model.is_root())
  {
  }

  void
  FieldSeries::clear_directory() const
  {
    if (!root)
      return;
    std::error_code ec;
    fs::remove(directory + "/fields.pvd", ec);
    const fs::path fields = fs::path(directory) / "fields";
    if (fs::is_directory(fields, ec))
      for (const auto &entry : fs::directory_iterator(fields, ec))
      {
        std::size_t number = 0;
        if (output::field_file_number(entry.path().filename().string(), number))
          fs::remove(entry.path(), ec);
      }
    output::create_directory(fields.string());
  }

  void
  FieldSeries::write_if_due(LoopState   &loop,
                            const double u,
                            const double stress)
  {
    if (u < loop.next_field)
      return;
    write(loop, u, stress);
    loop.next_field = (std::floor(u / interval) + 1.0) * interval;
  }

  void
  FieldSeries::write_final(LoopState &loop, const double u, const double stress)
  {
    if (loop.last_field_step != loop.step || record.entries().empty())
      write(loop, u, stress);
  }

  void
  FieldSeries::write(LoopState &loop, const double u, const double stress)
  {
    const std::size_t                  number   = record.entries().size();
    time_integration::LatticeDynamics &dynamics = model.dynamics();
    dynamics.gather_state();
    const double                         time = dynamics.time();
    const std::vector<output::FieldPart> each = parts();
    for (unsigned int k = 0; k < each.size(); ++k)
    {
      const output::FieldPart part = each[k];
      const std::string       name = output::field_file_name(part, number);
      if (part == output::FieldPart::lattice && root)
      {
        const output::LatticeFields fields(
          dynamics, time, loop.step, u, stress);
        output::write_vtu(directory + "/" + name, fields.piece());
      }
      record.add(time, name, k); // ParaView's part: one per model part
      loop.field_times.push_back(time);
    }
    model.write_far_fields(directory, number);
    if (root)
      record.write(directory + "/fields.pvd");
    loop.last_field_step = loop.step;
  }

  void
  FieldSeries::restore(const LoopState &loop)
  {
    const std::vector<double>            &times = loop.field_times;
    const std::vector<output::FieldPart> &each  = parts();
    // Each output's files are numbered by the first (write()).
    record.clear();
    for (std::size_t i = 0; i < times.size(); ++i)
      record.add(times[i],
                 output::field_file_name(each[i % each.size()],
                                         i - i % each.size()),
                 static_cast<unsigned int>(i % each.size()));
    if (!root)
      return;
    std::error_code ec;
    output::create_directory(directory + "/fields");
    for (const auto &entry : fs::directory_iterator(directory + "/fields", ec))
    {
      std::size_t number = 0;
      if (output::field_file_number(entry.path().filename().string(), number)
          && number >= times.size())
        fs::remove(entry.path(), ec);
    }
    if (record.entries().empty())
      fs::remove(directory + "/fields.pvd", ec);
    else
      record.write(directory + "/fields.pvd");
  }

  std::vector<output::FieldPart>
  FieldSeries::parts() const
  {
    std::vector<output::FieldPart> all = model.far_field_parts();
    all.insert(all.begin(), output::FieldPart::lattice);
    return all;
  }
} // namespace ldemfem
