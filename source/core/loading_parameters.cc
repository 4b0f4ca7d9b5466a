#include <ldemfem/core/parameter_entries.h>
#include <ldemfem/loading/grip_types.h>

#include <cmath>

namespace ldemfem
{
  namespace Patterns = dealii::Patterns;

  void
  LoadingParameters::declare(ParameterDeclarer &d)
  {
    const Patterns::Double non_negative(0.0);
    d.enter("Loading");
    d.add("Displacement rate",
          displacement_rate,
          non_negative,
          "[m/s] Velocity of the upper face once the ramp is over; 0: "
          "Strain rate times the specimen height. The default 0.05 m/s is "
          "quasi-static at every size (doc/quasi-static.md): hold it fixed "
          "across sizes, not the strain rate.");
    d.add("Strain rate",
          strain_rate,
          non_negative,
          "[1/s] Nominal strain rate, used when Displacement rate is 0.");
    d.add("Final displacement",
          final_displacement,
          non_negative,
          "[m] Displacement of the upper face at which the run stops; 0: "
          "run until the stress has fallen below 2 % of the peak after the "
          "peak.");
    d.add("Ramp time",
          ramp_time,
          non_negative,
          "[s] Time over which the rate grows smoothly from 0; 0: four "
          "times the time a longitudinal wave takes to cross the height.");
    d.add("Control",
          control,
          {{"constant rate", LoadingParameters::Control::constant_rate},
           {"quasi-static", LoadingParameters::Control::quasi_static}},
          "[-] constant rate: the upper face follows the displacement "
          "history (ramp, then Displacement rate) whatever the specimen "
          "does; quasi-static: the quasi-static limit of displacement "
          "control, the same history but the grip waits, where it is, while "
          "the model is unstable (a crack running on released elastic "
          "energy: kinetic energy beyond that of the whole specimen moving "
          "at the grip's speed above Hold kinetic fraction times the "
          "largest elastic energy so far) and starts again, with the ramp, "
          "once that kinetic energy has stayed below the fraction for a "
          "period of the slowest axial mode, 4 H / c (doc/quasi-static.md). "
          "Needs Time integration/Damping ratio > 0.");
    d.add("Hold kinetic fraction",
          hold_kinetic_fraction,
          non_negative,
          "[-] f of Control = quasi-static, in (0, 1): the model counts as "
          "unstable while K - M v_g^2 / 2 > f U_max (K kinetic energy, M the "
          "specimen's mass, v_g the grip's velocity, U_max the largest "
          "elastic energy so far), as settled once K <= f U_max for 4 H / "
          "c. 1e-3: settled means vibrations of about sqrt(f) = 3 % of the "
          "peak stress, and the loading itself gives K/U of about 4e-4 "
          "before the peak at the default rate.");
    d.leave();
  }

  void
  LoadingParameters::check(const Parameters      &prm,
                           const ParameterChecks &c) const
  {
    c.require_non_negative(displacement_rate, "m/s");
    c.require_non_negative(strain_rate, "1/s");
    if (displacement_rate == 0.0 && strain_rate == 0.0)
      c.fail(strain_rate,
             c.name(displacement_rate) + " and " + c.name(strain_rate)
               + " are both 0: nothing would load the specimen");
    c.require_non_negative(final_displacement, "m");
    c.require_non_negative(ramp_time, "s");
    if (!(hold_kinetic_fraction > 0.0 && hold_kinetic_fraction < 1.0))
      c.fail(hold_kinetic_fraction,
             c.show(hold_kinetic_fraction, "") + " is outside (0, 1)");
    const double &damping_ratio = prm.time_integration.damping_ratio;
    if (control == Control::quasi_static && !(damping_ratio > 0.0))
      c.fail(control,
             c.name(control) + " = quasi-static needs " + c.name(damping_ratio)
               + " > 0: without damping a model that was unstable never "
                 "settles, and the grip would wait for ever (for an undamped "
                 "run set "
               + c.name(control) + " = constant rate)");
  }

  void
  GripParameters::declare(ParameterDeclarer &d)
  {
    const Patterns::Double non_negative(0.0);
    const Patterns::Bool   boolean;
    d.enter("Grips");
    // The choices and their documentation: the registry of grip types.
    std::string names, documentation;
    for (const loading::GripType &grip : loading::grip_types())
    {
      names += (names.empty() ? "" : "|") + grip.name;
      documentation += (documentation.empty() ? "" : "; ") + grip.name + ": "
                       + grip.documentation;
    }
    d.add("Type",
          type,
          Patterns::Selection(names),
          "[-] " + documentation
            + ". With Coupling/Enabled = true the grips are the FE far "
              "fields' outer faces, fixed or rotating.");
    d.add("Held depth",
          held_depth,
          non_negative,
          "[m] Lattice nodes within this distance of a gripped face move "
          "with the grip. 0: the face nodes only; half a module: also the "
          "first row of module centres. Below half the specimen height.");
    d.add("Platen links",
          platen_links,
          boolean,
          "[-] true: complete the chains of centre links up to the glued "
          "faces with half links to the platen, so that a uniform strain "
          "is in equilibrium up to the grip.");
    d.add("Lateral restraint",
          lateral_restraint,
          {{"true", GripParameters::LateralRestraint::both_faces},
           {"false", GripParameters::LateralRestraint::none},
           {"lower", GripParameters::LateralRestraint::lower_face}},
          "[-] true: both faces clamped, the grips also hold the gripped "
          "nodes in x (no lateral contraction there); false: frictionless "
          "platens, the gripped nodes of both faces slide in x (the middle "
          "one of each face held against rigid sliding; platen nodes follow "
          "their link); lower: the lower face clamped (x, y, z held) and the "
          "upper face driven in y and free to slide in x (the tension test "
          "of the paper group's public code; Grips/Type = fixed only). With "
          "Coupling/Enabled = true the same on the FE far fields' outer "
          "faces (doc/model.md section 2b, doc/hybrid.md).");
    d.leave();
  }

  void
  GripParameters::check(const Parameters &prm, const ParameterChecks &c) const
  {
    c.require_non_negative(held_depth, "m");
    const double &height = prm.specimen.height;
    if (!(2.0 * held_depth < height))
      c.fail(held_depth,
             c.show(held_depth, "m") + " is not below half of " + c.name(height)
               + " = " + format_double(height) + " m");
    if (loading::grip_type(type).tilts
        && lateral_restraint == LateralRestraint::lower_face)
      c.fail(lateral_restraint,
             c.name(lateral_restraint) + " = lower needs " + c.name(type)
               + " = fixed: with " + type
               + " grips the lower face turns with "
                 "its hinged platen and the upper face slides freely, so the "
                 "specimen could turn as a whole about the lower hinge (use "
                 "true or false)");
    if (prm.coupling.enabled && type != "fixed" && type != "rotating")
      c.fail(type,
             c.name(type) + " = " + type
               + ": the hybrid's far fields have fixed and rotating grips "
                 "only");
  }

  void
  TimeIntegrationParameters::declare(ParameterDeclarer &d)
  {
    const Patterns::Double non_negative(0.0);
    d.enter("Time integration");
    d.add("Time step factor",
          time_step_factor,
          non_negative,
          "[-] dt = factor * 2 / omega_max, omega_max bounded by "
          "Gershgorin's theorem; in (0, 1].");
    d.add("Damping ratio",
          damping_ratio,
          non_negative,
          "[-] Mass-proportional damping c = 2 xi omega_1, omega_1 = pi "
          "sqrt(E/rho) / (2 H) the lowest axial frequency; >= 0.");
    d.leave();
  }

  void
  TimeIntegrationParameters::check(const Parameters &,
                                   const ParameterChecks &c) const
  {
    if (!(time_step_factor > 0.0 && time_step_factor <= 1.0))
      c.fail(time_step_factor,
             c.show(time_step_factor, "") + " is outside (0, 1]");
    c.require_non_negative(damping_ratio, "");
  }
} // namespace ldemfem
