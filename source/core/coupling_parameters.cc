#include <ldemfem/core/coupling_band.h>
#include <ldemfem/core/parameter_entries.h>

#include <cmath>
#include <fstream>

namespace ldemfem
{
  namespace Patterns = dealii::Patterns;

  void
  CouplingParameters::declare(ParameterDeclarer &d)
  {
    const Patterns::Double  non_negative(0.0);
    const Patterns::Integer count(0);
    const Patterns::Bool    boolean;
    d.enter("Coupling");
    d.add("Enabled",
          enabled,
          boolean,
          "[-] true: finite elements model the far field above and below "
          "a central lattice band (doc/hybrid.md); false: the whole "
          "specimen is lattice.");
    d.add("Lattice height",
          lattice_height,
          non_negative,
          "[m] Height of the central band that is lattice; in (0, "
          "Specimen/Height], or 0 (the default): automatic, 0.2 of the "
          "height but at least two overlaps and 16 breakable modules, the "
          "whole specimen as lattice if that is more than half of it "
          "(doc/hybrid.md section 11; the run prints what it chose).");
    d.add("Overlap width",
          overlap_width,
          non_negative,
          "[m] Width of the bridging zone where lattice and finite "
          "elements overlap; at most half of Lattice height, or 0 (the "
          "default): automatic, 2 modules.");
    d.add("Far field dimension",
          far_field_dimension,
          count,
          "[-] 2: plane-strain far field of quadrilaterals (per unit "
          "thickness times Specimen/Thickness), graded coarse in x and y "
          "away from the overlaps (needs Specimen/Plane strain = true); 3: "
          "hexahedra one module wide in x and z, graded in y only.");
    d.add("Far field law",
          far_field_law,
          {{"elastic", FarFieldLaw::elastic}, {"damage", FarFieldLaw::damage}},
          "[-] damage (the default): isotropic damage sigma = (1 - d(kappa)) C "
          "eps per FE "
          "cell, kappa the largest principal strain the cell has reached, "
          "d from the lattice's own bulk response up to its peak (Damage "
          "curve, or calibrated at the start of the run on a square of "
          "Calibration size between frictionless platens; "
          "far-field-law.csv); secant unloading, no softening "
          "(doc/hybrid.md section 10); elastic: linear elasticity with "
          "the lattice's stiffness, which misses the lattice's diffuse "
          "damage before the peak (delta_c about half, doc/hybrid.md "
          "section 7).");
    d.add("Damage curve",
          damage_curve,
          Patterns::Anything(),
          "[-] Far field law = damage: a CSV file with the columns strain "
          "and damage (a run's far-field-law.csv); empty: calibrate at the "
          "start of the run (a full-lattice run of a few seconds).");
    d.add("Calibration size",
          calibration_size,
          non_negative,
          "[m] Width and height of the square calibration specimen of Far "
          "field law = damage; at least 8 modules.");
    d.add("Damage update interval",
          damage_update_interval,
          count,
          "[steps] Far field law = damage: steps between two updates of "
          "the far field's damage; >= 1.");
    d.add("Damage tolerance",
          damage_tolerance,
          non_negative,
          "[-] Far field law = damage: the far field's stiffness takes the "
          "damage reached once some cell's has grown by this much since it "
          "was last applied (each application rebuilds the stiffness); 0: "
          "at every update; below 1.");
    d.leave();
  }

  void
  CouplingParameters::check(const Parameters      &prm,
                            const ParameterChecks &c) const
  {
    if (!enabled)
      return;
    const double &height = prm.specimen.height;
    const double  L      = prm.lattice.module_size;
    if (!(lattice_height >= 0.0 && lattice_height <= height))
      c.fail(lattice_height,
             c.show(lattice_height, "m") + " is outside (0, " + c.name(height)
               + " = " + format_double(height) + " m] (0: automatic)");
    if (!(overlap_width >= 0.0))
      c.fail(overlap_width,
             c.show(overlap_width, "m")
               + " is negative (0: automatic, 2 modules)");
    if (lattice_height > 0.0 && overlap_width == 0.0
        && lattice_height < 2.0 * automatic_overlap_modules * L - 1e-12)
      c.fail(lattice_height,
             c.show(lattice_height, "m")
               + " is below two automatic overlaps of "
               + std::to_string(automatic_overlap_modules) + " modules of "
               + format_double(L) + " m (set " + c.name(overlap_width) + ")");
    if (far_field_law == FarFieldLaw::damage)
    {
      if (damage_curve.empty())
        c.require_modules(calibration_size, prm.lattice.module_size);
      if (damage_curve.empty()
          && !(calibration_size >= 8.0 * prm.lattice.module_size - 1e-12))
        c.fail(calibration_size,
               c.show(calibration_size, "m") + " is below 8 modules of "
                 + format_double(prm.lattice.module_size) + " m");
      if (!damage_curve.empty() && !std::ifstream(damage_curve))
        c.fail(damage_curve,
               c.name(damage_curve) + " = " + damage_curve
                 + ": cannot read the file");
      if (!(damage_tolerance < 1.0))
        c.fail(damage_tolerance,
               c.show(damage_tolerance, "") + " is not below 1");
      if (damage_update_interval < 1)
        c.fail(damage_update_interval,
               c.name(damage_update_interval) + " = 0 must be at least 1");
    }
    if (lattice_height > 0.0 && overlap_width > 0.0
        && !(overlap_width < lattice_height))
      c.fail(overlap_width,
             c.show(overlap_width, "m") + " is not below "
               + c.name(lattice_height) + " = " + format_double(lattice_height)
               + " m");
    if (far_field_dimension != 2 && far_field_dimension != 3)
      c.fail(far_field_dimension,
             c.name(far_field_dimension) + " = "
               + std::to_string(far_field_dimension) + " must be 2 or 3");
    const auto &plane_strain = prm.specimen.plane_strain;
    if (far_field_dimension == 2 && !plane_strain)
      c.fail(far_field_dimension,
             c.name(far_field_dimension)
               + " = 2 is a plane-strain far field: it needs "
               + c.name(plane_strain) + " = true (or use 3)");
    const auto &shape = prm.specimen.shape;
    if (shape != SpecimenParameters::Shape::prism)
      c.fail(enabled,
             c.name(enabled) + " = true needs " + c.name(shape)
               + " = prism (the hybrid does not cut dog-bones yet)");
  }
} // namespace ldemfem
