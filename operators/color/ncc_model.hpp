#pragma once
// color.ncc_model — the modified NCC colour model of a person (paper §4.1.1) and its binary image.
//
// Inputs:   image  (image, trigger)           BGR8 frame
//           region (json, latest, optional)   a new startup region [x, y, w, h] (or {"region": [...]}):
//                                             the model is built again from the frame it arrives with
// Outputs:  masks  (mask)  every frame once a model exists: one mask named `name`, 255 where a
//                          pixel's chromaticity lies inside the model's rectangle
//           model  (json)  on the frames that build the model: {"kind": "ncc", "r": [lo, hi],
//                          "g": [lo, hi], "mean": [μr, μg], "sigma": [σr, σg], "k", "region",
//                          "pixels", "intensity": [lo, hi] (intensity = model only)}
// Params:   region (json [x, y, w, h] or [], dynamic)  startup region; [] = the image's middle
//                  quarter of the width and third of the height
//           rebuild (bool, dynamic)  set to true: build the model again from the next frame
//           k (number 0.1..10, default 1, dynamic)  bounds μ ∓ k·σ (the paper: k = 1)
//           min_intensity (int 0..255, default 10)  pixels darker (mean of R, G, B) are never
//                  inside: their chromaticity is sensor noise
//           intensity (off|model, default off)  model: also bound the intensity to μ_I ∓ k_I·σ_I
//           intensity_k (number 0.1..10, default 2)  k_I
//           name (string, default "person")  name of the output mask
//           after (s 0..600, default 0)  the first model is built from the first frame at least
//                  this long after the node's first frame (startup-person: time to step into the
//                  region after being asked); later rebuilds are at once
//           store (string, default "")  also keep every model built in the process's person
//                  models (person_models.hpp) under this id; "new" = a fresh id "person-N"
//           person (string, default "")  start with the stored model of this person id instead
//                  of building one (follow-person); a rebuild replaces it as usual. An id that was
//                  never stored is a configuration error
// Events:   model.built {kind, region, r, g, pixels, id}  a model was (re)built; id with `store`
//
// The model is the rectangle r_l..r_h × g_l..g_h in NCC space, r = R/(R+G+B), g = G/(R+G+B),
// r_l/h = μ_r ∓ k·σ_r, g_l/h = μ_g ∓ k·σ_g over the startup region. Per frame no pixel is
// divided: r_l ≤ R/S ⇔ r_l·S ≤ R with S = R+G+B, so each bound becomes an integer comparison
// (bounds in 1/4096, rounded outwards), in a branch-free loop left to the compiler's vectoriser (its
// speed is not measured yet). NCC throws
// intensity away, so black, grey and white clothes all look alike (their chromaticity is near
// (1/3, 1/3)); `intensity: model` adds an intensity band that tells dark clothes from white walls.

#include <array>
#include <optional>

#include "engine/node.hpp"
#include "operators/color/startup_region.hpp"

namespace fovea::ops {

// The integer form of a model: a pixel (B, G, R) with S = B + G + R is inside when
// s_lo ≤ S ≤ s_hi, r_lo·S ≤ 4096·R ≤ r_hi·S and g_lo·S ≤ 4096·G ≤ g_hi·S.
struct NccBox {
  static constexpr int kScale = 4096;
  int r_lo = 0, r_hi = kScale, g_lo = 0, g_hi = kScale;
  int s_lo = 1, s_hi = 765;
};
// 0/255 mask of the BGR8 pixels inside `box`.
void ncc_box_mask(const cv::Mat& bgr, const NccBox& box, cv::Mat& mask);

class NccModel final : public Node {
 public:
  static constexpr In<cv::Mat> kImage{0};
  static constexpr In<JsonValue> kRegion{1};
  static constexpr Out<Masks> kMasks{0};
  static constexpr Out<JsonValue> kModel{1};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void update(const Params& p) override;
  void process(Context& ctx) override;

 private:
  json build(const cv::Mat& bgr, const cv::Rect& region);
  void read(const Params& p);

  StartupRegion startup_;
  double k_ = 1, intensity_k_ = 2;
  int min_intensity_ = 10;
  bool use_intensity_ = false;
  std::string name_, store_;
  double after_ = 0;
  std::optional<double> first_stamp_;  // the node's first frame, for `after`
  // Statistics of the last build: mean and σ of r, g and intensity (kept so that k can change).
  std::array<double, 6> stats_{};
  bool built_ = false;
  NccBox box_;
  void set_box();
};

}  // namespace fovea::ops
