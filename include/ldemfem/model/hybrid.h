#ifndef ldemfem_model_hybrid_h
#define ldemfem_model_hybrid_h

#include <ldemfem/model/model.h>

#include <memory>

namespace ldemfem
{
  namespace coupling
  {
    class HybridModel;
  }

  namespace model
  {
    /**
     * The hybrid of `Coupling/Enabled` (doc/hybrid.md): a central lattice
     * band of `Coupling/Lattice height` (coupling::HybridGeometry) tied by
     * bridging zones to finite-element far fields above and below it, whose
     * outer faces are the grips (coupling::HybridModel, its far fields
     * shared among the ranks of the communicator).
     */
    class Hybrid : public Model
    {
    public:
      /// The model of @p prm on the ranks of @p communicator, its far
      /// fields damaged after @p far_field_law (elastic if empty).
      /// Collective.
      Hybrid(const Parameters                &prm,
             MPI_Comm                         communicator,
             const constitutive::DamageCurve &far_field_law = {});
      ~Hybrid() override;

      /// coupling::HybridModel::max_frequency_bound().
      double max_frequency_bound() const override;

      /// coupling::HybridModel::set_time_step().
      void set_time_step(const double time_step, const double damping) override;

      /// coupling::HybridModel::step().
      void step(const double next_displacement) override;

      /// coupling::HybridModel::lower_support_force().
      double support_force() const override;

      /// coupling::HybridModel::energies().
      time_integration::Energies energies() override;

      /// The specimen's density times its volume (the far fields' and the
      /// band's nodal masses are weighted in the overlaps).
      double mass() const override;

      /// The lower and the upper far field.
      std::vector<output::FieldPart> far_field_parts() const override;

      /// coupling::HybridModel::write_fe_fields() into `fields/`; throws
      /// std::logic_error if a file's name is not output::field_file_name().
      void write_far_fields(const std::string &directory,
                            const std::size_t  number) const override;

      /// coupling::HybridModel::save_state().
      void save_state(
        std::map<std::string, std::vector<double>> &reals) const override;

      /// coupling::HybridModel::restore_state().
      void restore_state(
        const std::map<std::string, std::vector<double>> &reals) override;

      /// The far fields' cells and DOFs and the bridged lattice nodes.
      FarFieldCounts far_field_counts() const override;

      /// coupling::HybridModel::step_seconds().
      std::optional<std::array<double, 3>> step_seconds() const override;

      /// The tilting platens (doc/model.md §2c).
      std::size_t n_platens() const override;

      /// The rotation [rad] of platen @p p.
      double platen_rotation(const std::size_t p) const override;

      /// coupling::HybridModel::far_field_strain().
      double far_field_strain() const override;

    private:
      const double                           specimen_mass;
      std::unique_ptr<coupling::HybridModel> coupled;
    };
  } // namespace model
} // namespace ldemfem

#endif
