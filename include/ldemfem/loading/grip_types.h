#ifndef ldemfem_loading_grip_types_h
#define ldemfem_loading_grip_types_h

#include <ldemfem/loading/grips.h>

#include <string>
#include <vector>

namespace ldemfem
{
  namespace loading
  {
    /**
     * One kind of grip of a full lattice, chosen by name with `Grips/Type`
     * (doc/model.md §2): the registry of grip_types(). To add a grip: its
     * apply function in a pair of files of loading/ (as grips.h does for
     * fixed and rotating grips) and one entry in grip_types() (the
     * selection of `Grips/Type` and its documentation follow from it).
     */
    struct GripType
    {
      /// Its value of `Grips/Type`.
      std::string name;
      /// What it does, for the documentation of `Grips/Type`.
      std::string documentation;
      /// Hold and drive the gripped nodes of a lattice; the arguments as
      /// for apply_fixed_grips().
      GripNodes (*apply)(const lattice::Lattice            &lattice,
                         const double                       held_depth,
                         const bool                         plane_strain,
                         time_integration::LatticeDynamics &dynamics,
                         const LateralRestraint             restraint);
      /// Whether each face is a platen that tilts: then `Lateral restraint
      /// = lower` is a mechanism (the specimen turns about the lower
      /// hinge) and is refused.
      bool tilts;
    };

    /// Every grip type, in the order `Grips/Type` lists them.
    const std::vector<GripType> &grip_types();

    /// The grip type named @p name; std::invalid_argument naming the known
    /// ones if there is none.
    const GripType &grip_type(const std::string &name);
  } // namespace loading
} // namespace ldemfem

#endif
