#ifndef ldemfem_model_model_h
#define ldemfem_model_model_h

#include <ldemfem/constitutive/damage_curve.h>
#include <ldemfem/core/parameters.h>
#include <ldemfem/lattice/lattice.h>
#include <ldemfem/output/field_files.h>
#include <ldemfem/random/weibull_field.h>
#include <ldemfem/time_integration/lattice_dynamics.h>
#include <ldemfem/time_integration/model_state.h>

#include <mpi.h>

#include <array>
#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

/**
 * @file
 * The model a run steps (doc/model.md): the full lattice, or the hybrid of
 * a lattice band and finite-element far fields (doc/hybrid.md). No deal.II
 * in this header.
 */

namespace ldemfem
{
  namespace model
  {
    /// The size of a model's finite-element part (zero for a full lattice).
    struct FarFieldCounts
    {
      /// Active FE cells.
      std::size_t cells = 0;
      /// FE degrees of freedom.
      std::size_t dofs = 0;
      /// Lattice nodes tied to the FE.
      std::size_t bridged_nodes = 0;
    };

    /**
     * The model of a specimen as the simulator steps it: a lattice with its
     * dynamics (the bars' strengths drawn from `Material`, the lattice shared
     * among the MPI ranks of MPI_COMM_WORLD), held by its grips, maybe tied
     * to more. This class builds and holds the lattice and its dynamics;
     * an implementation chooses the lattice and adds the rest: FullLattice
     * (the whole specimen, held by loading::GripNodes) or Hybrid (a central
     * band tied to coupling::HybridModel's far fields).
     *
     * Every call is made once per step or less, never per bar or node.
     */
    class Model
    {
    public:
      virtual ~Model();

      /// The lattice (the whole specimen or the band).
      const lattice::Lattice &
      lattice() const
      {
        return *lattice_;
      }

      /// Its dynamics.
      time_integration::LatticeDynamics &
      dynamics()
      {
        return *dynamics_;
      }

      /// Its dynamics.
      const time_integration::LatticeDynamics &
      dynamics() const
      {
        return *dynamics_;
      }

      /// Mean and CV of the fracture energies drawn for the bars.
      const random::SampleStatistics &
      realised_fracture_energy() const
      {
        return realised_gf;
      }

      /// The section the stress is over [m^2]: a dog-bone's neck, a
      /// prism's width, times the thickness.
      double
      cross_section() const
      {
        return section;
      }

      /// The stress at the lower support [Pa]: support_force() over
      /// cross_section().
      double
      support_stress() const
      {
        return support_force() / section;
      }

      /// An upper bound of the model's highest angular frequency [rad/s];
      /// the stable step is 2 over it.
      virtual double max_frequency_bound() const = 0;

      /// Time step [s] and mass-proportional damping c [1/s].
      virtual void set_time_step(const double time_step, const double damping)
        = 0;

      /// One step; the pulled grip goes to @p next_displacement [m].
      virtual void step(const double next_displacement) = 0;

      /// The y-force of the lower support on the specimen [N], positive in
      /// tension.
      virtual double support_force() const = 0;

      /// The energies of the whole model [J] (completes the lattice's step
      /// first where it was deferred).
      virtual time_integration::Energies energies() = 0;

      /// Say that energies() will be called right after the next step(),
      /// so that the step may sum what it can of them on its way (a hint:
      /// energies() is the same with or without it).
      virtual void
      request_energies()
      {
      }

      /// The specimen's mass [kg].
      virtual double mass() const = 0;

      /// The far fields' parts of a field output, after the lattice's (none
      /// for a full lattice).
      virtual std::vector<output::FieldPart> far_field_parts() const = 0;

      /**
       * Write the files of far_field_parts() for the field output numbered
       * @p number (output::field_file_name()) into @p directory, the output
       * directory. Collective.
       */
      virtual void write_far_fields(const std::string &directory,
                                    const std::size_t  number) const = 0;

      /**
       * Add the state beyond the lattice's arrays, scalars and platens to
       * the checkpoint entries @p reals (on the first rank; the others may
       * add nothing). Collective.
       */
      virtual void
      save_state(std::map<std::string, std::vector<double>> &reals) const = 0;

      /// Restore what save_state() wrote, from @p reals, after the lattice's
      /// state; throws std::invalid_argument naming an entry that is missing
      /// or of the wrong size. Collective.
      virtual void
      restore_state(const std::map<std::string, std::vector<double>> &reals)
        = 0;

      /// The size of the finite-element part.
      virtual FarFieldCounts far_field_counts() const = 0;

      /// Wall time [s] of this rank's steps by part (lattice, far fields,
      /// coupling), if the model has parts.
      virtual std::optional<std::array<double, 3>> step_seconds() const = 0;

      /// The ranks that share this model (MPI_COMM_WORLD, or a group's own
      /// communicator when a study runs several models at once).
      MPI_Comm
      communicator() const
      {
        return comm;
      }

      /// Whether this is rank 0 of communicator(): the rank that writes
      /// the model's files.
      bool is_root() const;

      /// The number of tilting platens (`Grips/Type = rotating`: 2, lower
      /// and upper; otherwise 0).
      virtual std::size_t n_platens() const = 0;

      /// The rotation [rad] of platen @p p (0 lower, 1 upper), counter-
      /// clockwise about z.
      virtual double platen_rotation(const std::size_t p) const = 0;

      /// The largest principal strain [-] in the finite-element far
      /// field now, outside the overlaps (a hybrid's; 0 for the full
      /// lattice). Collective.
      virtual double
      far_field_strain() const
      {
        return 0.0;
      }

    protected:
      /**
       * The dynamics of @p lattice with the bar strengths of `Material` and
       * `Random seed` of @p prm (a Weibull field, correlated if
       * `Correlation length` > 0), shared among the ranks of @p communicator
       * (one thread per rank unless OMP_NUM_THREADS is set); the stress is
       * over @p cross_section [m^2].
       */
      Model(const Parameters                 &prm,
            std::unique_ptr<lattice::Lattice> lattice,
            const double                      cross_section,
            MPI_Comm                          communicator);

    private:
      std::unique_ptr<lattice::Lattice>                  lattice_;
      random::SampleStatistics                           realised_gf{0, 0};
      std::unique_ptr<time_integration::LatticeDynamics> dynamics_;
      double                                             section;
      MPI_Comm                                           comm;
    };

    /// The model of @p prm: Hybrid if `Coupling/Enabled` (its far fields
    /// damaged after @p far_field_law, elastic if that is empty),
    /// FullLattice otherwise, shared among the ranks of @p communicator.
    /// Collective.
    std::unique_ptr<Model>
    make_model(const Parameters                &prm,
               MPI_Comm                         communicator  = MPI_COMM_WORLD,
               const constitutive::DamageCurve &far_field_law = {});
  } // namespace model
} // namespace ldemfem

#endif
