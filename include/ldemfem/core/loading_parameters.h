#ifndef ldemfem_core_loading_parameters_h
#define ldemfem_core_loading_parameters_h

/**
 * @file
 * The parameters of the loading: `subsection Loading`, `subsection Grips`
 * and `subsection Time integration` (doc/interface.md §2).
 * Declared and checked side by side in source/core/loading_parameters.cc; SI
 * units throughout.
 */

#include <string>

namespace ldemfem
{
  class ParameterDeclarer;
  class ParameterChecks;
  struct Parameters;

  /// `subsection Loading`.
  struct LoadingParameters
  {
    /// `Displacement rate` [m/s] of the upper face; 0: `Strain rate` times
    /// the specimen height. The default is quasi-static for every size
    /// (doc/quasi-static.md).
    double displacement_rate = 0.05;
    /// `Strain rate` [1/s], used when `Displacement rate` is 0.
    double strain_rate = 0.0;
    /// `Final displacement` [m]; 0: run until the stress has fallen below 2 %
    /// of the peak after the peak.
    double final_displacement = 0.0;
    /// `Ramp time` [s] over which the rate grows smoothly from 0; 0: four
    /// times the time a longitudinal wave takes to cross the height.
    double ramp_time = 0.0;
    /// `Control`: how the grip moves (doc/quasi-static.md).
    enum class Control
    {
      /// `constant rate`: the displacement history, whatever the model does.
      constant_rate,
      /// `quasi-static`: the same history, but the grip waits while the
      /// model is unstable (loading::QuasiStaticControl).
      quasi_static
    };
    Control control = Control::quasi_static;
    /// `Hold kinetic fraction` f [-] of `Control = quasi-static`: the model
    /// is unstable while its kinetic energy beyond that of the whole
    /// specimen moving at the grip's speed exceeds f times the largest
    /// elastic energy so far, and has settled once it has stayed below f
    /// U_max for a period of the slowest axial mode.
    double hold_kinetic_fraction = 1e-3;

    /// Declare the entries of this subsection, bound to these fields (their
    /// values now are the defaults).
    void declare(ParameterDeclarer &d);

    /// Check these values, alone and with the rest of @p prm (of which this
    /// is a part), naming each entry as @p c knows it.
    void check(const Parameters &prm, const ParameterChecks &c) const;
  };

  /// `subsection Grips`.
  struct GripParameters
  {
    /// `Type`: the name of a grip of the registry loading::grip_types()
    /// ("fixed", "rotating").
    std::string type = "fixed";
    /// `Held depth` [m]: lattice nodes within this distance of a gripped
    /// face move with the grip. 0: the face nodes only; half a module: also
    /// the first row of module centres.
    double held_depth = 0.0;
    /// `Platen links`: complete the chains of centre links up to the glued
    /// faces with half links to the platen (lattice::Lattice), so that a
    /// uniform strain is in equilibrium up to the grip.
    bool platen_links = true;
    /// `Lateral restraint`: what the grips do to the gripped nodes in x
    /// (loading::apply_fixed_grips(), doc/model.md §2b).
    enum class LateralRestraint
    {
      /// `true`: both faces clamped, the gripped nodes held in x too.
      both_faces,
      /// `false`: frictionless platens, the gripped nodes slide in x.
      none,
      /// `lower`: the lower face clamped, the upper face free to slide in x.
      lower_face
    };
    LateralRestraint lateral_restraint = LateralRestraint::none;

    /// Declare the entries of this subsection, bound to these fields (their
    /// values now are the defaults).
    void declare(ParameterDeclarer &d);

    /// Check these values, alone and with the rest of @p prm (of which this
    /// is a part), naming each entry as @p c knows it.
    void check(const Parameters &prm, const ParameterChecks &c) const;
  };

  /// `subsection Time integration`.
  struct TimeIntegrationParameters
  {
    /// `Time step factor` [-]: dt = factor * 2 / omega_max, with omega_max
    /// bounded by Gershgorin's theorem. In (0, 1].
    double time_step_factor = 0.9;
    /// `Damping ratio` [-]: mass-proportional damping c = 2 xi omega_1, with
    /// omega_1 = pi sqrt(E/rho) / (2 H) the lowest axial frequency of the
    /// specimen fixed at one end.
    double damping_ratio = 0.05;

    /// Declare the entries of this subsection, bound to these fields (their
    /// values now are the defaults).
    void declare(ParameterDeclarer &d);

    /// Check these values, alone and with the rest of @p prm (of which this
    /// is a part), naming each entry as @p c knows it.
    void check(const Parameters &prm, const ParameterChecks &c) const;
  };
} // namespace ldemfem

#endif
