#pragma once
//! Every random draw of a run comes from its one seed, split per stage: each stage owns a
//! generator seeded from (seed, stage), so adding draws to one stage never shifts another's
//! and a run is a function of (scenario, seed) alone. Normal draws use libstdc++'s
//! std::normal_distribution (the same numbers on every machine with the same standard library).
#include <cstdint>
#include <random>

namespace cdpr::sim {

enum class RandomStage : std::uint32_t {
  perturbation = 1,  //!< the true robot's anchor offsets
  sensing = 2,       //!< measurement noise
};

std::mt19937_64 stage_generator(std::uint64_t seed, RandomStage stage);

}  // namespace cdpr::sim
