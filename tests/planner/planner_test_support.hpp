#pragma once
// Shared by the planner tests: the blocksworld files copied from ../shared/data/pddl/ and the
// optimal plan lengths of instance-1 ... instance-12 (issue 8).

#include <string>
#include <vector>

#include "sequencer/planner/pddl.hpp"

namespace fovea::seq::test {

inline std::string blocks_file(const std::string& name) {
  return std::string(FOVEA_SOURCE_DIR) + "/tests/data/pddl/blocks/" + name + ".pddl";
}

inline std::string blocks_instance(int i) { return blocks_file("instance-" + std::to_string(i)); }

inline const std::vector<int>& blocks_optimal_lengths() {
  static const std::vector<int> lengths{6, 10, 6, 12, 10, 16, 12, 10, 20, 20, 22, 20};
  return lengths;
}

inline const pddl::Domain& blocks_domain() {
  static const pddl::Domain d = pddl::read_domain_file(blocks_file("domain"));
  return d;
}

}  // namespace fovea::seq::test
