#ifndef ldemfem_time_integration_instruction_sets_h
#define ldemfem_time_integration_instruction_sets_h

namespace ldemfem
{
  namespace time_integration
  {
    /**
     * The instruction sets the step's vector loops are compiled for
     * (LatticeDynamics's bar batches and kicks, StructuredRows's row
     * kernel): each loop is compiled once per set with
     * LDEMFEM_FOR_EACH_INSTRUCTION_SET and the best one the processor has is
     * chosen at run time (LDEMFEM_CHOOSE). Those files are built with
     * `-ffp-contract=off` (no fused multiply-add), so every set gives the
     * same bits.
     */
    enum class InstructionSet
    {
      baseline,
      avx2,
      avx512
    };

    /// The best of the instruction sets that this processor has.
    InstructionSet best_instruction_set();

    /// "baseline", "avx2" or "avx512".
    const char *name(const InstructionSet set);

    /// Of three versions of a function, the one for best_instruction_set().
    template <typename Function>
    Function
    choose(const Function baseline, const Function avx2, const Function avx512)
    {
      switch (best_instruction_set())
      {
        case InstructionSet::avx512:
          return avx512;
        case InstructionSet::avx2:
          return avx2;
        default:
          return baseline;
      }
    }
  } // namespace time_integration
} // namespace ldemfem

/**
 * STAMP(suffix, attribute) once per instruction set, with the function
 * attribute that compiles a function for it (none for the baseline), e.g.
 * `#define STAMP(s, a) a void f_##s() { f_body(); }`.
 */
#if defined(__GNUC__) && defined(__x86_64__)
#define LDEMFEM_FOR_EACH_INSTRUCTION_SET(STAMP) \
  STAMP(baseline, )                             \
  STAMP(avx2, __attribute__((target("avx2"))))  \
  STAMP(avx512, __attribute__((target("avx512f,prefer-vector-width=512"))))
/// The version of `name##_<set>` (stamped as above) for the processor.
#define LDEMFEM_CHOOSE(name)                           \
  ::ldemfem::time_integration::choose(name##_baseline, \
                                      name##_avx2,     \
                                      name##_avx512)
#else
#define LDEMFEM_FOR_EACH_INSTRUCTION_SET(STAMP) STAMP(baseline, )
#define LDEMFEM_CHOOSE(name) name##_baseline
#endif

#endif
