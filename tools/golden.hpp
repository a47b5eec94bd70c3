#pragma once
// Comparison of a golden case's outputs with its expected/ folder: JSON lines exactly except
// floating-point numbers (within a tolerance), images within a pixel tolerance, other files byte
// for byte. Differences come back as readable sentences.

#include <filesystem>
#include <string>
#include <vector>

#include "engine/packet.hpp"

namespace fovea::cli {

struct Tolerances {
  double number = 1e-9;   // absolute, for non-integer JSON numbers
  int pixel = 0;          // per channel
  int max_report = 20;    // differences reported per file
};

// Compares every file under `expected` with the same relative path under `actual`.
std::vector<std::string> compare_trees(const std::filesystem::path& expected, const std::filesystem::path& actual,
                                       const Tolerances& tol);

std::vector<std::string> compare_jsonl(const std::filesystem::path& expected, const std::filesystem::path& actual,
                                       const std::string& name, const Tolerances& tol);
std::vector<std::string> compare_images(const std::filesystem::path& expected, const std::filesystem::path& actual,
                                        const std::string& name, const Tolerances& tol);

}  // namespace fovea::cli
