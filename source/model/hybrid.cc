#include <ldemfem/coupling/hybrid_model.h>
#include <ldemfem/model/hybrid.h>

#include <mpi.h>

#include <stdexcept>

namespace ldemfem
{
  namespace model
  {
    namespace
    {
      /// The lattice of the band; the supports and the pulled face are FE.
      std::unique_ptr<lattice::Lattice>
      band_lattice(const Parameters &prm)
      {
        return std::make_unique<lattice::Lattice>(
          coupling::HybridGeometry::from(prm).lattice_grid(),
          prm.material.poissons_ratio,
          prm.material.density);
      }
    } // namespace

    namespace
    {
      /// The hybrid's options: the defaults, with @p far_field_law.
      coupling::HybridOptions
      options_with(const constitutive::DamageCurve &far_field_law)
      {
        coupling::HybridOptions options;
        options.far_field_damage = far_field_law;
        return options;
      }
    } // namespace

    Hybrid::Hybrid(const Parameters                &prm,
                   MPI_Comm                         communicator,
                   const constitutive::DamageCurve &far_field_law)
      : Model(prm,
              band_lattice(prm),
              prm.specimen.width * prm.specimen.thickness,
              communicator)
      , specimen_mass(prm.material.density * prm.specimen.width
                      * prm.specimen.height * prm.specimen.thickness)
      , coupled(
          std::make_unique<coupling::HybridModel>(prm,
                                                  dynamics(),
                                                  options_with(far_field_law),
                                                  communicator))
    {
    }

    Hybrid::~Hybrid() = default;

    double
    Hybrid::max_frequency_bound() const
    {
      return coupled->max_frequency_bound();
    }

    void
    Hybrid::set_time_step(const double time_step, const double damping)
    {
      coupled->set_time_step(time_step, damping);
    }

    void
    Hybrid::step(const double next_displacement)
    {
      coupled->step(next_displacement);
    }

    double
    Hybrid::support_force() const
    {
      return coupled->lower_support_force();
    }

    time_integration::Energies
    Hybrid::energies()
    {
      return coupled->energies();
    }

    double
    Hybrid::mass() const
    {
      return specimen_mass;
    }

    std::vector<output::FieldPart>
    Hybrid::far_field_parts() const
    {
      return {output::FieldPart::lower_far_field,
              output::FieldPart::upper_far_field};
    }

    void
    Hybrid::write_far_fields(const std::string &directory,
                             const std::size_t  number) const
    {
      const std::array<std::string, 2> files
        = coupled->write_fe_fields(directory + "/fields", number);
      const std::vector<output::FieldPart> parts = far_field_parts();
      for (std::size_t i = 0; i < files.size(); ++i)
        if ("fields/" + files[i] != output::field_file_name(parts[i], number))
          throw std::logic_error("the far field was written as fields/"
                                 + files[i] + ", not as "
                                 + output::field_file_name(parts[i], number));
    }

    void
    Hybrid::save_state(std::map<std::string, std::vector<double>> &reals) const
    {
      coupled->save_state(reals);
    }

    void
    Hybrid::restore_state(
      const std::map<std::string, std::vector<double>> &reals)
    {
      coupled->restore_state(reals);
    }

    FarFieldCounts
    Hybrid::far_field_counts() const
    {
      return {coupled->n_fe_cells(),
              coupled->n_fe_dofs(),
              coupled->n_bridged_nodes()};
    }

    std::optional<std::array<double, 3>>
    Hybrid::step_seconds() const
    {
      return coupled->step_seconds();
    }

    std::size_t
    Hybrid::n_platens() const
    {
      return coupled->n_platens();
    }

    double
    Hybrid::far_field_strain() const
    {
      return coupled->far_field_strain();
    }

    double
    Hybrid::platen_rotation(const std::size_t p) const
    {
      return coupled->platen_rotation(p);
    }
  } // namespace model
} // namespace ldemfem
