#include "cdpr/sim/random_source.hpp"

namespace cdpr::sim {

std::mt19937_64 stage_generator(std::uint64_t seed, RandomStage stage) {
  std::seed_seq sequence{static_cast<std::uint32_t>(seed & 0xffffffffu),
                         static_cast<std::uint32_t>(seed >> 32), static_cast<std::uint32_t>(stage)};
  return std::mt19937_64(sequence);
}

}  // namespace cdpr::sim
