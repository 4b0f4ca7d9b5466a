#ifndef ldemfem_core_coupling_parameters_h
#define ldemfem_core_coupling_parameters_h

/**
 * @file
 * The parameters of the hybrid: `subsection Coupling` (doc/interface.md
 * §2, doc/hybrid.md).
 * Declared and checked side by side in source/core/coupling_parameters.cc; SI
 * units throughout.
 */

#include <string>

namespace ldemfem
{
  class ParameterDeclarer;
  class ParameterChecks;
  struct Parameters;

  /// `subsection Coupling`.
  struct CouplingParameters
  {
    /// `Enabled`: false, the whole specimen is lattice.
    bool enabled = false;
    /// `Lattice height` [m] of the central lattice band; 0: automatic
    /// (choose_coupling_band()).
    double lattice_height = 0.0;
    /// `Overlap width` [m] of the bridging zone; 0: automatic, 2 modules.
    double overlap_width = 0.0;
    /// `Far field dimension`: 2, plane-strain quadrilaterals graded coarse
    /// in x and y (hanging nodes); 3, hexahedra one module wide in x and z.
    unsigned int far_field_dimension = 2;
    /// `Far field law`: what the far field's material does (doc/hybrid.md
    /// §10).
    enum class FarFieldLaw
    {
      /// `elastic`: linear elasticity with the lattice's cubic stiffness.
      elastic,
      /// `damage`: isotropic damage calibrated on the lattice
      /// (fe::CellDamage, calibrate_far_field()).
      damage
    };
    FarFieldLaw far_field_law = FarFieldLaw::damage;
    /// `Damage curve`: a CSV file with the columns strain and damage (as
    /// far-field-law.csv); empty: calibrated at the start of the run.
    std::string damage_curve;
    /// `Calibration size` b [m] of the square calibration specimen.
    double calibration_size = 0.2;
    /// `Damage update interval` [steps] between two updates of the far
    /// field's damage.
    unsigned int damage_update_interval = 10;
    /// `Damage tolerance` [-]: the far field's stiffness takes the damage
    /// once some cell's has grown by this much since last applied.
    double damage_tolerance = 0.002;

    /// Declare the entries of this subsection, bound to these fields (their
    /// values now are the defaults).
    void declare(ParameterDeclarer &d);

    /// Check these values, alone and with the rest of @p prm (of which this
    /// is a part), naming each entry as @p c knows it.
    void check(const Parameters &prm, const ParameterChecks &c) const;
  };
} // namespace ldemfem

#endif
