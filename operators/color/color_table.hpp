#pragma once
// The colour table (graphs/models/colors.json, docs/object-recognition.md): the paper's named
// colours (§3.1) as RGB bounds or as a rectangle in NCC chromaticity, each with an optional
// intensity condition. color.threshold segments with it; the object model base names its colours.
//
// File form (version 1):
//   {"version": 1, "doc": "...",
//    "colors": {"red":   {"ncc": {"r": [0.45, 1.0], "g": [0.0, 0.28]}, "intensity": [60, 765]},
//               "brown": {"rgb": {"r": [60, 160], "g": [30, 110], "b": [0, 80]}}, ...}}
// * `ncc`: r = R/(R+G+B) and g = G/(R+G+B) must lie inside both closed intervals.
// * `rgb`: each channel (0..255) inside its closed interval.
// * `intensity`: R+G+B (0..765) inside the closed interval. NCC removes intensity, so white,
//   grey and black are an NCC rectangle around the grey point (1/3, 1/3) plus an intensity
//   interval; chromatic colours use a minimum intensity because the chromaticity of dark pixels
//   is mostly noise. Default for `ncc` entries [1, 765] (R+G+B = 0 has no chromaticity and never
//   matches), for `rgb` entries [0, 765].
// A malformed table is a list of diagnostics naming the file and the JSON pointer.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/diagnostic.hpp"

namespace fovea {

struct ColorRule {
  enum class Space { ncc, rgb };
  std::string name;
  Space space = Space::ncc;
  // ncc: [lo, hi] of r and g (0..1); rgb: [lo, hi] of R, G, B (0..255).
  std::array<double, 2> r{0, 1}, g{0, 1};
  std::array<int, 2> red{0, 255}, green{0, 255}, blue{0, 255};
  std::array<int, 2> intensity{0, 765};  // R+G+B
};

struct ColorTable {
  std::string file, doc;
  int version = 1;
  std::vector<ColorRule> colors;  // in name order (JSON objects have no order)
  const ColorRule* find(const std::string& name) const;
  std::string names() const;  // "red, green, ..." for messages
};

// The pseudo-colour that stands for every colour of the table (the paper's `nocolor`).
inline constexpr const char* kNoColor = "nocolor";

Diagnostics load_color_table(const std::filesystem::path& file, ColorTable& out);

// The rules for the requested names, in request order; `nocolor` expands to the whole table (in
// name order).
// A name asked for twice counts once. An unknown name is a diagnostic at `pointer`/index (a
// parameter pointer, no file) whose message names the table file.
std::vector<ColorRule> select_colors(const ColorTable& table, const std::vector<std::string>& names,
                                     const std::string& pointer, Diagnostics& errors);

}  // namespace fovea
