#pragma once
// Mutants of config texts for the fuzz test: mutant k is a mutation of originals[k % n],
// drawn from a generator seeded with `seed` (the same list for the same seed).
#include <string>
#include <vector>

namespace millfire::test {

struct ConfigMutant {
  std::string toml;
  std::string motion_table;  // where not empty: motion_table.csv, which the config names beside it
};

std::vector<ConfigMutant> config_mutants(const std::vector<std::string>& originals, int count, unsigned seed);

}  // namespace millfire::test
