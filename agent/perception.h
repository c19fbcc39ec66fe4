// The agent's perception of its own sensor frame (paper Fig. 1, "Sensor Evaluation"): colour
// segmentation of the camera image into, per target colour, the stimuli V_L, V_C,
// V_R of that colour's vision neurons; distances into D_x, contacts into C_x and the target
// sensor into T per colour. The agent knows the colours of the targets, not where they are.
#ifndef BIOFORAGE_AGENT_PERCEPTION_H_
#define BIOFORAGE_AGENT_PERCEPTION_H_

#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "core/proto/config.pb.h"
#include "core/types.h"

namespace bioforage::agent {

struct PerceptionParams {
  double hue_tolerance_deg = 10.0;  // a pixel matches a colour within +- this hue, deg
  double min_saturation = 0.35;     // HSV saturation floor, [0, 1]
  double min_value = 0.2;           // HSV value floor, [0, 1]
  double saturation_px = 2.0;       // pixels of a colour in a third for V_x = 1
  int min_blob_px = 1;              // connected blobs smaller than this are ignored
  double avoid_distance_m = 0.25;   // D_x stimulus is 0 beyond this distance
  static PerceptionParams FromConfig(const config::Experiment& config);
};

// What perception hands the network for one frame.
struct Percept {
  std::vector<std::array<double, 3>> vision;  // per colour: V_L, V_C, V_R in [0, 1]
  std::vector<std::array<int, 3>> pixels;     // per colour: matching pixels per third
  std::vector<int> blobs;                     // per colour: blobs kept
  std::vector<double> target;                 // per colour: 1 if the target sensor shows it
  std::array<double, 3> proximity{};          // D_L, D_C, D_R stimulus in [0, 1]
  std::array<double, 3> contact{};            // C_L, C_C, C_R: 0 or 1
};

class Perception {
 public:
  // colours: config::Colour values, one per S&SM, in the config's target order.
  Perception(const std::vector<int>& colours, const PerceptionParams& params);

  // Fills `out` (reusing its storage). Throws std::invalid_argument if the image's size does
  // not match width * height * 3.
  void Process(const SensorData& frame, Percept* out);

  // The mapping of a distance reading (m, from the body edge) to the D_x stimulus:
  // clamp(1 - d / avoid_distance_m, 0, 1).
  double Proximity(double distance_m) const;

  const std::vector<int>& colours() const { return colours_; }
  const PerceptionParams& params() const { return p_; }
  // The binary mask of the last Process for colour index i (255 where the colour was seen).
  const cv::Mat& mask(int i) const { return masks_[i]; }

 private:
  struct HueRange {
    cv::Scalar lo1, hi1;  // OpenCV 8-bit HSV bounds (H in 0 .. 179, S and V in 0 .. 255)
    bool two = false;     // hue range wraps around 0: a second range
    cv::Scalar lo2, hi2;
  };
  // The colour lookup table: an RGB value's match bits (bit i: colour index i), filled on
  // first sight of each RGB value from OpenCV's own RGB -> HSV conversion of that one pixel,
  // so a frame costs one lookup per pixel instead of an HSV conversion and an inRange per
  // colour. A frame of the world's renderer holds a handful of distinct values; open
  // addressing with linear probing, kLutSize slots, a value that finds the table full is
  // classified afresh (slower, same result).
  static constexpr int kLutSize = 1024;  // a power of two
  uint32_t MatchBits(uint32_t rgb);
  uint32_t Classify(uint32_t rgb) const;
  // The 8-connected components of `mask`'s non-zero pixels (what cv::connectedComponents
  // finds, without its per-call allocations): labels_ (0 background, l > 0 the component) and
  // areas_[l - 1] (its pixels); returns the number of components.
  int LabelBlobs(const cv::Mat& mask);
  void EraseSmallBlobs(cv::Mat& mask);

  std::vector<int> colours_;
  PerceptionParams p_;
  std::vector<HueRange> ranges_;
  std::vector<uint32_t> lut_key_;   // rgb | kLutUsed, 0 if the slot is free
  std::vector<uint32_t> lut_bits_;  // match bits of that rgb
  int lut_used_ = 0;
  std::vector<uint32_t> bits_;  // per pixel of the last frame: its match bits
  std::vector<cv::Mat> masks_;
  std::vector<int> labels_;  // LabelBlobs: per pixel, its component (0: none)
  std::vector<int> areas_;   // per component, its pixels
  std::vector<int> stack_;   // the flood fill's pixels to visit
};

}  // namespace bioforage::agent

#endif  // BIOFORAGE_AGENT_PERCEPTION_H_
