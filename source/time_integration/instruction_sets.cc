#include <ldemfem/time_integration/instruction_sets.h>

namespace ldemfem
{
  namespace time_integration
  {
    InstructionSet
    best_instruction_set()
    {
#if defined(__GNUC__) && defined(__x86_64__)
      __builtin_cpu_init();
      if (__builtin_cpu_supports("avx512f"))
        return InstructionSet::avx512;
      if (__builtin_cpu_supports("avx2"))
        return InstructionSet::avx2;
#endif
      return InstructionSet::baseline;
    }

    const char *
    name(const InstructionSet set)
    {
      switch (set)
      {
        case InstructionSet::avx512:
          return "avx512";
        case InstructionSet::avx2:
          return "avx2";
        default:
          return "baseline";
      }
    }
  } // namespace time_integration
} // namespace ldemfem
