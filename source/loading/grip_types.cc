#include <ldemfem/loading/grip_types.h>

#include <stdexcept>

namespace ldemfem
{
  namespace loading
  {
    const std::vector<GripType> &
    grip_types()
    {
      static const std::vector<GripType> types{
        {"fixed",
         "lower face fixed, upper face moved rigidly without rotation "
         "(apply_fixed_grips())",
         apply_fixed_grips,
         false},
        {"rotating",
         "each face a rigid platen hinged at its middle that tilts freely "
         "about z, the lower hinge fixed, the upper one pulled "
         "(apply_rotating_grips())",
         apply_rotating_grips,
         true}};
      return types;
    }

    const GripType &
    grip_type(const std::string &name)
    {
      std::string known;
      for (const GripType &type : grip_types())
      {
        if (type.name == name)
          return type;
        known += (known.empty() ? "" : ", ") + type.name;
      }
      throw std::invalid_argument("no grip type \"" + name
                                  + "\" (the grip types are " + known + ")");
    }
  } // namespace loading
} // namespace ldemfem
