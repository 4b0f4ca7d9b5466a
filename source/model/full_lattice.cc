#include <ldemfem/lattice/specimen_shape.h>
#include <ldemfem/loading/grip_types.h>
#include <ldemfem/model/full_lattice.h>

#include <cmath>

namespace ldemfem
{
  namespace model
  {
    namespace
    {
      unsigned int
      n_modules(const double length, const double module_size)
      {
        return static_cast<unsigned int>(std::lround(length / module_size));
      }

      /// The lattice of the specimen of @p prm.
      std::unique_ptr<lattice::Lattice>
      specimen_lattice(const Parameters &prm)
      {
        const SpecimenParameters &sp = prm.specimen;
        const double              L  = prm.lattice.module_size;
        lattice::ModuleGrid       grid;
        grid.n_x         = n_modules(sp.width, L);
        grid.n_y         = n_modules(sp.height, L);
        grid.n_z         = n_modules(sp.thickness, L);
        grid.module_size = L;
        return std::make_unique<lattice::Lattice>(
          grid,
          prm.material.poissons_ratio,
          prm.material.density,
          prm.grips.platen_links,
          sp.shape == SpecimenParameters::Shape::dogbone
            ? lattice::dogbone_modules(grid,
                                       sp.effective_neck_width(),
                                       sp.effective_notch_radius())
            : std::vector<bool>());
      }

      loading::LateralRestraint
      lateral_restraint(const GripParameters::LateralRestraint restraint)
      {
        using Restraint = GripParameters::LateralRestraint;
        return restraint == Restraint::none
                 ? loading::LateralRestraint::none
                 : (restraint == Restraint::lower_face
                      ? loading::LateralRestraint::lower_face
                      : loading::LateralRestraint::both_faces);
      }
    } // namespace

    // The nominal stress is over the narrowest section: the neck of a
    // dog-bone (the width of a prism).
    FullLattice::FullLattice(const Parameters &prm, MPI_Comm communicator)
      : Model(prm,
              specimen_lattice(prm),
              prm.specimen.effective_neck_width() * prm.specimen.thickness,
              communicator)
    {
      // The grip of Grips/Type, from the registry (loading/grip_types.h).
      grips = loading::grip_type(prm.grips.type)
                .apply(lattice(),
                       prm.grips.held_depth,
                       prm.specimen.plane_strain,
                       dynamics(),
                       lateral_restraint(prm.grips.lateral_restraint));
    }

    double
    FullLattice::max_frequency_bound() const
    {
      return dynamics().max_frequency_bound();
    }

    void
    FullLattice::set_time_step(const double time_step, const double damping)
    {
      dynamics().set_time_step(time_step, damping);
    }

    void
    FullLattice::step(const double next_displacement)
    {
      dynamics().step_deferred(next_displacement);
    }

    double
    FullLattice::support_force() const
    {
      return dynamics().bar_force_sum(grips.lower, 1);
    }

    void
    FullLattice::request_energies()
    {
      dynamics().request_energies();
    }

    time_integration::Energies
    FullLattice::energies()
    {
      dynamics().complete_step();
      return dynamics().energies();
    }

    double
    FullLattice::mass() const
    {
      double sum = 0.0;
      for (const double m : lattice().mass)
        sum += m;
      return sum;
    }

    std::vector<output::FieldPart>
    FullLattice::far_field_parts() const
    {
      return {};
    }

    void
    FullLattice::write_far_fields(const std::string &, const std::size_t) const
    {
    }

    void
    FullLattice::save_state(std::map<std::string, std::vector<double>> &) const
    {
    }

    void
    FullLattice::restore_state(
      const std::map<std::string, std::vector<double>> &)
    {
    }

    FarFieldCounts
    FullLattice::far_field_counts() const
    {
      return {};
    }

    std::optional<std::array<double, 3>>
    FullLattice::step_seconds() const
    {
      return std::nullopt;
    }

    std::size_t
    FullLattice::n_platens() const
    {
      return dynamics().n_platens();
    }

    double
    FullLattice::platen_rotation(const std::size_t p) const
    {
      return dynamics().platen_rotation(p);
    }
  } // namespace model
} // namespace ldemfem
