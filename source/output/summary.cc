#include <ldemfem/loading/quasi_static_control.h>
#include <ldemfem/output/files.h>
#include <ldemfem/output/summary.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>

namespace ldemfem
{
  namespace output
  {
    namespace
    {
      using nlohmann::json;

      /// @p x, or NaN (written as null) if it is not finite.
      double
      json_number(const double x)
      {
        return std::isfinite(x) ? x : std::numeric_limits<double>::quiet_NaN();
      }

      /// The class by the curve's delta_50 / delta_c; "none" when delta_50
      /// was not reached.
      std::string
      class_by_curve(const postprocess::CurveCharacteristics &c)
      {
        return std::isfinite(c.delta_50_over_delta_c)
                 ? postprocess::to_string(postprocess::class_by_curve(
                   c.delta_50_over_delta_c, postprocess::curve_ratio_tolerance))
                 : std::string("none");
      }

      json
      grip_holds(const GripHoldsReport &report)
      {
        const loading::QuasiStaticControl &control = *report.control;
        const auto                        &st      = control.state();
        json                               holds   = json::array();
        double                             held    = 0.0;
        std::size_t                        forced  = 0;
        for (const auto &h : st.holds)
        {
          holds.push_back({{"start", h.start},
                           {"end", h.end},
                           {"displacement", h.displacement},
                           {"forced", h.forced}});
          held += h.end - h.start;
          forced += h.forced ? 1 : 0;
        }
        if (st.held)
          holds.push_back({{"start", st.hold_start},
                           {"end", nullptr},
                           {"displacement", st.hold_displacement},
                           {"forced", false}});
        return {{"count", control.n_holds()},
                {"held_steps", st.held_steps},
                {"held_seconds_ended", held},
                {"forced_releases", forced},
                {"check_interval_steps", report.check_interval_steps},
                {"settling_time", control.settings().settling_time},
                {"kinetic_fraction", control.settings().kinetic_fraction},
                {"holds", holds}};
      }
    } // namespace

    void
    write_summary(const std::string &path, const RunReport &r)
    {
      const ModelSize &m = r.model;
      json             summary;
      summary["model"]
        = {{"nodes", m.nodes},
           {"dofs", 3 * m.nodes},
           {"bars", m.bars},
           {"platen_nodes", m.platen_nodes},
           {"platen_links", m.platen_links},
           {"fe_cells", m.fe_cells},
           {"fe_dofs", m.fe_dofs},
           {"bridged_nodes", m.bridged_nodes},
           {"modules", m.modules},
           {"lattice_bytes", m.lattice_bytes},
           {"resident_bytes_after_setup", m.resident_bytes_after_setup},
           {"estimated_bytes_after_setup", m.estimated_bytes_after_setup},
           {"mpi_ranks", m.mpi_ranks},
           {"threads_per_rank", m.threads_per_rank}};
      if (r.coupling)
      {
        const CouplingReport &c = *r.coupling;
        summary["model"]["coupling"]
          = {{"hybrid", c.hybrid},
             {"automatic_band", c.automatic_band},
             {"automatic_overlap", c.automatic_overlap},
             {"lattice_height", c.hybrid ? json(c.lattice_height) : json()},
             {"overlap_width", c.hybrid ? json(c.overlap_width) : json()},
             {"band_modules", c.band_modules},
             {"overlap_modules", c.overlap_modules},
             {"height_modules", c.height_modules},
             {"far_field_law", c.hybrid ? json(c.far_field_law) : json()},
             {"reason", c.reason}};
      }
      summary["time_step"]                = r.time_step;
      summary["damping"]                  = r.damping;
      summary["displacement_rate"]        = r.displacement_rate;
      summary["ramp_time"]                = r.ramp_time;
      summary["class_by_curve_tolerance"] = postprocess::curve_ratio_tolerance;
      summary["loading_control"]          = r.loading_control;
      summary["setup_seconds"]            = r.setup_seconds;
      summary["fracture_energy_realised"]
        = {{"mean", r.fracture_energy_realised.mean},
           {"cv", r.fracture_energy_realised.cv}};
      if (r.stepped)
      {
        const time_integration::Energies        &e = r.energies;
        const postprocess::CurveCharacteristics &c = r.curve;
        const postprocess::Brittleness          &b = r.brittleness;
        summary["steps"]                           = r.steps;
        summary["wall_seconds"]                    = r.wall_seconds;
        summary["loop_seconds"]                    = r.loop_seconds;
        summary["mpi_seconds"]                     = r.mpi_seconds;
        if (r.hybrid_step_seconds)
        {
          const std::array<double, 3> &t = *r.hybrid_step_seconds;
          summary["hybrid_step_seconds"]
            = {{"lattice", t[0]}, {"far_fields", t[1]}, {"coupling", t[2]}};
        }
        summary["results"]
          = {{"sigma_p", c.sigma_p},
             {"delta_c", c.delta_c},
             {"delta_u", json_number(c.delta_u)},
             {"delta_50", json_number(c.delta_50)},
             {"delta_50_over_delta_c", json_number(c.delta_50_over_delta_c)},
             {"s", b.s},
             {"s_E", b.s_E},
             {"s_ldem", b.s_ldem},
             {"class_by_s", postprocess::to_string(b.class_by_s)},
             {"class_by_curve", class_by_curve(c)},
             {"failed", r.failed},
             {"damaged_bars", r.bars.damaged},
             {"broken_bars", r.bars.broken},
             {"dissipated_energy", e.fracture},
             {"external_work", e.external_work},
             {"elastic_energy", e.elastic},
             {"kinetic_energy", e.kinetic},
             {"damping_energy", e.damping},
             {"energy_balance_error", e.balance_error()},
             {"max_kinetic_over_elastic_before_peak",
              r.max_kinetic_over_elastic_before_peak}};
        if (r.grip_holds)
          summary["results"]["grip_holds"] = grip_holds(*r.grip_holds);
        if (r.far_field_strain)
        {
          const FarFieldStrainReport &f = *r.far_field_strain;
          summary["results"]["far_field_strain"]
            = {{"at_peak", f.at_peak},
               {"reference", f.reference},
               {"reference_kind", f.reference_kind},
               {"warning_fraction", f.fraction},
               {"warning", f.warning},
               {"message",
                f.warning ? json(far_field_warning_line(f)) : json()}};
        }
        if (r.platen_rotation_at_peak)
          summary["results"]["platen_rotation_at_peak"]
            = {{"lower", (*r.platen_rotation_at_peak)[0]},
               {"upper", (*r.platen_rotation_at_peak)[1]}};
      }
      write_file_atomically(path, summary.dump(2) + "\n");
    }

    void
    print_report(const RunReport &r)
    {
      const ModelSize                         &m = r.model;
      const postprocess::CurveCharacteristics &c = r.curve;
      const postprocess::Brittleness          &b = r.brittleness;
      const time_integration::Energies        &e = r.energies;
      std::printf(
        "ldemfem: %ux%ux%u modules of %.4g m, %zu nodes (%zu DOF), %zu bars "
        "(+ %zu platen links), dt %.4g s\n",
        m.modules[0],
        m.modules[1],
        m.modules[2],
        m.module_size,
        m.nodes,
        3 * m.nodes,
        m.bars,
        m.platen_links,
        r.time_step);
      std::printf("  end        %s at step %zu, u = %.4g um\n",
                  r.failed ? "complete failure (stress below 2 % of the peak)"
                           : "final displacement",
                  r.steps,
                  r.final_displacement * 1e6);
      std::printf("  sigma_p    %.4g MPa   delta_c %.4g um   delta_u %.4g um   "
                  "delta_50 %.4g um\n",
                  c.sigma_p * 1e-6,
                  c.delta_c * 1e6,
                  c.delta_u * 1e6,
                  c.delta_50 * 1e6);
      std::printf(
        "  class      s %.3g (%s)   delta_50/delta_c %.3g (%s)   s_E %.3g   "
        "s_LDEM %.3g\n",
        b.s,
        postprocess::to_string(b.class_by_s).c_str(),
        c.delta_50_over_delta_c,
        class_by_curve(c).c_str(),
        b.s_E,
        b.s_ldem);
      std::printf("  bars       %zu damaged, %zu broken of %zu\n",
                  r.bars.damaged,
                  r.bars.broken,
                  m.bars + m.platen_links);
      std::printf("  energy     external work %.4g J, dissipated %.4g J, "
                  "balance error %.2g %%, max K/U before the peak %.2g\n",
                  e.external_work,
                  e.fracture,
                  e.external_work > 0
                    ? 100.0 * e.balance_error() / e.external_work
                    : 0.0,
                  r.max_kinetic_over_elastic_before_peak);
      if (r.grip_holds)
      {
        const loading::QuasiStaticControl &control = *r.grip_holds->control;
        const std::size_t                  held    = control.state().held_steps;
        std::printf("  grip       quasi-static: %zu holds, %zu steps held "
                    "(%.3g %% of the run)\n",
                    control.n_holds(),
                    held,
                    r.steps > 0 ? 100.0 * held / r.steps : 0.0);
      }
      std::printf("  time       set-up %.3g s, loop %.3g s (%.3g steps/s)%s\n",
                  r.setup_seconds,
                  r.loop_seconds,
                  r.loop_seconds > 0 ? r.loop_steps / r.loop_seconds : 0.0,
                  r.restored_from.empty() ? "" : ", since the restart");
      if (r.checkpoints_written > 0 || !r.restored_from.empty())
        std::printf("  restart    %zu checkpoints written%s%s\n",
                    r.checkpoints_written,
                    r.restored_from.empty() ? "" : "; continued from ",
                    r.restored_from.c_str());
      std::printf("  output     %s/: parameters.prm summary.json curve.csv "
                  "fields.pvd (%zu fields)%s\n",
                  r.output_directory.c_str(),
                  r.field_files,
                  r.plots ? " curve.png damage.png" : "");
      std::fflush(stdout);
    }

    std::string
    coupling_line(const CouplingReport &c)
    {
      char line[512];
      if (!c.hybrid)
        std::snprintf(line,
                      sizeof line,
                      "hybrid: Coupling/Lattice height = 0: %s",
                      c.reason.c_str());
      else
        std::snprintf(line,
                      sizeof line,
                      "hybrid: lattice band %.4g m (%ld of %ld modules), "
                      "overlaps %.4g m (%ld modules), far field %s: %s",
                      c.lattice_height,
                      c.band_modules,
                      c.height_modules,
                      c.overlap_width,
                      c.overlap_modules,
                      c.far_field_law.c_str(),
                      c.reason.c_str());
      return line;
    }

    std::string
    far_field_warning_line(const FarFieldStrainReport &f)
    {
      if (!f.warning)
        return "";
      const bool elastic = f.reference_kind == "first_damage";
      char       line[640];
      std::snprintf(
        line,
        sizeof line,
        "ldemfem: warning: at the peak the far field's largest principal "
        "strain is %.3g, %.2f of %s %.3g (warned above %.2f): %s",
        f.at_peak,
        f.reference > 0 ? f.at_peak / f.reference : 0.0,
        elastic ? "the lattice's first-damage strain (mean eps_p)"
                : "the calibrated damage law's last strain (its peak)",
        f.reference,
        f.fraction,
        elastic ? "the elastic far field carries strain at which the lattice "
                  "damages, so the hybrid misses that damage (delta_c short; "
                  "Coupling/Far field law = damage, doc/hybrid.md section 11)"
                : "the far field is near the strain at which the lattice "
                  "localises, which it cannot do: a crack may belong outside "
                  "the band (a taller Coupling/Lattice height, doc/hybrid.md "
                  "section 11)");
      return line;
    }

    void
    print_dry_run(const RunReport &r)
    {
      const ModelSize &m = r.model;
      std::cout << "dry run: " << m.nodes << " nodes, " << 3 * m.nodes
                << " DOF, " << m.bars << " bars (+ " << m.platen_links
                << " platen links), time step " << r.time_step << " s, set-up "
                << r.setup_seconds << " s, resident "
                << m.resident_bytes_after_setup / 1048576.0 << " MiB\n";
    }
  } // namespace output
} // namespace ldemfem
