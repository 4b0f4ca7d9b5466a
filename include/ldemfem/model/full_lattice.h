#ifndef ldemfem_model_full_lattice_h
#define ldemfem_model_full_lattice_h

#include <ldemfem/loading/grips.h>
#include <ldemfem/model/model.h>

namespace ldemfem
{
  namespace model
  {
    /**
     * The whole specimen as a lattice (doc/model.md): a prism or a dog-bone
     * of `Specimen` in modules of `Lattice/Module size`, with platen links
     * if `Grips/Platen links`, held by fixed or rotating grips
     * (loading::apply_fixed_grips(), loading::apply_rotating_grips()) with
     * `Grips/Lateral restraint`. Stepped by
     * LatticeDynamics::step_deferred(): each step's second half kick is left
     * to the next step, completed by energies() and by the field and
     * checkpoint writers (LatticeDynamics::gather_state()).
     */
    class FullLattice : public Model
    {
    public:
      /// The model of @p prm on the ranks of @p communicator. Collective.
      FullLattice(const Parameters &prm, MPI_Comm communicator);

      /// LatticeDynamics::max_frequency_bound().
      double max_frequency_bound() const override;

      /// LatticeDynamics::set_time_step().
      void set_time_step(const double time_step, const double damping) override;

      /// LatticeDynamics::step_deferred().
      void step(const double next_displacement) override;

      /// The bar forces on the nodes of the lower grip, in y.
      double support_force() const override;

      /// LatticeDynamics::energies(), the step completed first.
      time_integration::Energies energies() override;

      /// LatticeDynamics::request_energies().
      void request_energies() override;

      /// The sum of the lattice's nodal masses.
      double mass() const override;

      /// None.
      std::vector<output::FieldPart> far_field_parts() const override;

      /// Nothing to write.
      void write_far_fields(const std::string &directory,
                            const std::size_t  number) const override;

      /// Nothing beyond the lattice's state.
      void save_state(
        std::map<std::string, std::vector<double>> &reals) const override;

      /// Nothing beyond the lattice's state.
      void restore_state(
        const std::map<std::string, std::vector<double>> &reals) override;

      /// Zero.
      FarFieldCounts far_field_counts() const override;

      /// None: the lattice is the whole model.
      std::optional<std::array<double, 3>> step_seconds() const override;

      /// The tilting platens (doc/model.md §2c).
      std::size_t n_platens() const override;

      /// The rotation [rad] of platen @p p.
      double platen_rotation(const std::size_t p) const override;

    private:
      loading::GripNodes grips;
    };
  } // namespace model
} // namespace ldemfem

#endif
