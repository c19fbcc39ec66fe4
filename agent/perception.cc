#include "agent/perception.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "core/colours.h"
#include "core/util/stage_stats.h"

namespace bioforage::agent {

PerceptionParams PerceptionParams::FromConfig(const config::Experiment& config) {
  const config::Brain& b = config.brain();
  PerceptionParams p;
  p.hue_tolerance_deg = b.vision_hue_tolerance_deg();
  p.min_saturation = b.vision_min_saturation();
  p.min_value = b.vision_min_value();
  p.saturation_px = b.vision_saturation_px();
  p.min_blob_px = b.vision_min_blob_px();
  p.avoid_distance_m = b.avoid_distance_m();
  return p;
}

Perception::Perception(const std::vector<int>& colours, const PerceptionParams& params)
    : colours_(colours), p_(params) {
  if (colours_.empty()) throw std::invalid_argument("perception needs a target colour");
  if (colours_.size() > 31) throw std::invalid_argument("perception handles at most 31 colours");
  if (!(p_.hue_tolerance_deg > 0 && p_.hue_tolerance_deg < 90)) {
    throw std::invalid_argument("vision_hue_tolerance_deg must be in (0, 90)");
  }
  if (!(p_.saturation_px > 0)) throw std::invalid_argument("vision_saturation_px must be > 0");
  if (!(p_.avoid_distance_m > 0)) throw std::invalid_argument("avoid_distance_m must be > 0");
  const double s_min = std::ceil(std::clamp(p_.min_saturation, 0.0, 1.0) * 255.0);
  const double v_min = std::ceil(std::clamp(p_.min_value, 0.0, 1.0) * 255.0);
  for (int c : colours_) {
    // OpenCV's 8-bit hue is degrees / 2, in 0 .. 179.
    const double h = Info(c).hue_deg / 2.0;
    const double tol = p_.hue_tolerance_deg / 2.0;
    double lo = std::ceil(h - tol), hi = std::floor(h + tol);
    HueRange r;
    if (lo < 0) {
      r.two = true;
      r.lo1 = cv::Scalar(0, s_min, v_min);
      r.hi1 = cv::Scalar(hi, 255, 255);
      r.lo2 = cv::Scalar(180 + lo, s_min, v_min);
      r.hi2 = cv::Scalar(179, 255, 255);
    } else if (hi > 179) {
      r.two = true;
      r.lo1 = cv::Scalar(lo, s_min, v_min);
      r.hi1 = cv::Scalar(179, 255, 255);
      r.lo2 = cv::Scalar(0, s_min, v_min);
      r.hi2 = cv::Scalar(hi - 180, 255, 255);
    } else {
      r.lo1 = cv::Scalar(lo, s_min, v_min);
      r.hi1 = cv::Scalar(hi, 255, 255);
    }
    ranges_.push_back(r);
  }
  masks_.resize(colours_.size());
  lut_key_.assign(kLutSize, 0);
  lut_bits_.assign(kLutSize, 0);
}

double Perception::Proximity(double distance_m) const {
  if (!(distance_m < p_.avoid_distance_m)) return 0.0;  // also for NaN
  return std::clamp(1.0 - distance_m / p_.avoid_distance_m, 0.0, 1.0);
}

void Perception::Process(const SensorData& frame, Percept* out) {
  const stats::ScopedStage timed(stats::Stage::kPerception);
  const size_t n = colours_.size();
  out->vision.assign(n, {0.0, 0.0, 0.0});
  out->pixels.assign(n, {0, 0, 0});
  out->blobs.assign(n, 0);
  out->target.assign(n, 0.0);
  for (int x = 0; x < 3; ++x) {
    out->proximity[x] = Proximity(frame.range_m[x]);
    out->contact[x] = frame.contact[x] ? 1.0 : 0.0;
  }
  for (size_t i = 0; i < n; ++i) {
    if (frame.ground_colour == colours_[i]) out->target[i] = 1.0;
  }

  const int w = frame.width, h = frame.height;
  if (w <= 0 || h <= 0 || frame.rgb.size() != static_cast<size_t>(w) * h * 3) {
    if (w == 0 && h == 0 && frame.rgb.empty()) return;  // no camera image: nothing seen
    throw std::invalid_argument("camera image of " + std::to_string(frame.rgb.size()) +
                                " bytes does not match " + std::to_string(w) + " x " +
                                std::to_string(h) + " RGB");
  }
  // Each pixel's match bits, from the lookup table; `seen` has the bits of any pixel.
  const size_t pixels = static_cast<size_t>(w) * h;
  bits_.resize(pixels);
  const uint8_t* p = frame.rgb.data();
  uint32_t last_rgb = 0xffffffffu, last_bits = 0, seen = 0;
  for (size_t k = 0; k < pixels; ++k, p += 3) {
    const uint32_t rgb = (uint32_t{p[0]} << 16) | (uint32_t{p[1]} << 8) | p[2];
    if (rgb != last_rgb) {
      last_rgb = rgb;
      last_bits = MatchBits(rgb);
    }
    bits_[k] = last_bits;
    seen |= last_bits;
  }
  // Left, centre and right thirds: [0, b1), [b1, w - b1), [w - b1, w), symmetric.
  const int b1 = (w + 1) / 3;
  const int bounds[4] = {0, b1, w - b1, w};
  for (size_t i = 0; i < n; ++i) {
    cv::Mat& mask = masks_[i];
    mask.create(h, w, CV_8U);
    const uint32_t bit = uint32_t{1} << i;
    if ((seen & bit) == 0) {
      std::fill_n(mask.ptr<uint8_t>(0), pixels, uint8_t{0});  // (setTo allocates a scratch)
      continue;
    }
    for (int y = 0; y < h; ++y) {
      uint8_t* m = mask.ptr<uint8_t>(y);
      const uint32_t* b = bits_.data() + static_cast<size_t>(y) * w;
      for (int x = 0; x < w; ++x) m[x] = (b[x] & bit) ? 255 : 0;
    }
    // Blobs: 8-connected components; those below min_blob_px are noise and are erased.
    const int labels = LabelBlobs(mask);
    int kept = 0;
    bool erase = false;
    for (int l = 1; l <= labels; ++l) {
      if (areas_[l - 1] >= p_.min_blob_px) {
        ++kept;
      } else {
        erase = true;
      }
    }
    if (erase) EraseSmallBlobs(mask);
    out->blobs[i] = kept;
    for (int x = 0; x < 3; ++x) {
      int px = 0;
      for (int y = 0; y < h; ++y) {
        const uint8_t* m = mask.ptr<uint8_t>(y);
        for (int u = bounds[x]; u < bounds[x + 1]; ++u) px += m[u] != 0;
      }
      out->pixels[i][x] = px;
      out->vision[i][x] = std::min(1.0, px / p_.saturation_px);
    }
  }
}

int Perception::LabelBlobs(const cv::Mat& mask) {
  const int w = mask.cols, h = mask.rows;
  const size_t pixels = static_cast<size_t>(w) * h;
  if (labels_.size() != pixels) {  // sized once per frame size: no allocation per frame
    labels_.resize(pixels);
    areas_.reserve(pixels);
    stack_.reserve(pixels);
  }
  std::fill(labels_.begin(), labels_.end(), 0);
  areas_.clear();
  const uint8_t* m = mask.ptr<uint8_t>(0);  // continuous: made by Mat::create
  for (size_t start = 0; start < pixels; ++start) {
    if (m[start] == 0 || labels_[start] != 0) continue;
    const int label = static_cast<int>(areas_.size()) + 1;
    int area = 0;
    labels_[start] = label;
    stack_.clear();
    stack_.push_back(static_cast<int>(start));
    while (!stack_.empty()) {  // each pixel is labelled when pushed, so pushed once
      const int k = stack_.back();
      stack_.pop_back();
      ++area;
      const int x = k % w, y = k / w;
      for (int ny = std::max(y - 1, 0); ny <= std::min(y + 1, h - 1); ++ny) {
        for (int nx = std::max(x - 1, 0); nx <= std::min(x + 1, w - 1); ++nx) {
          const int nk = ny * w + nx;
          if (m[nk] != 0 && labels_[nk] == 0) {
            labels_[nk] = label;
            stack_.push_back(nk);
          }
        }
      }
    }
    areas_.push_back(area);
  }
  return static_cast<int>(areas_.size());
}

void Perception::EraseSmallBlobs(cv::Mat& mask) {
  uint8_t* m = mask.ptr<uint8_t>(0);
  for (size_t k = 0; k < labels_.size(); ++k) {
    if (m[k] != 0 && areas_[labels_[k] - 1] < p_.min_blob_px) m[k] = 0;
  }
}

uint32_t Perception::MatchBits(uint32_t rgb) {
  constexpr uint32_t kUsed = uint32_t{1} << 31;
  const uint32_t key = rgb | kUsed;
  // A multiplicative hash of the 24 bits (Knuth), the top bits as the slot.
  uint32_t slot = (rgb * 2654435761u) >> (32 - 10);
  static_assert(kLutSize == 1 << 10);
  for (int probe = 0; probe < kLutSize; ++probe, slot = (slot + 1) & (kLutSize - 1)) {
    if (lut_key_[slot] == key) return lut_bits_[slot];
    if (lut_key_[slot] == 0) {
      const uint32_t bits = Classify(rgb);
      if (lut_used_ < kLutSize / 2) {  // keep probes short: at most half full
        lut_key_[slot] = key;
        lut_bits_[slot] = bits;
        ++lut_used_;
      }
      return bits;
    }
  }
  return Classify(rgb);
}

uint32_t Perception::Classify(uint32_t rgb) const {
  // OpenCV's own 8-bit conversion and bounds, on one pixel: the very HSV values (and so the
  // very matches) that cvtColor and inRange give for this pixel in a whole image.
  const uint8_t px[3] = {static_cast<uint8_t>(rgb >> 16), static_cast<uint8_t>(rgb >> 8),
                         static_cast<uint8_t>(rgb)};
  const cv::Mat one(1, 1, CV_8UC3, const_cast<uint8_t*>(px));
  uint8_t hsv_px[3];
  cv::Mat hsv(1, 1, CV_8UC3, hsv_px);
  cv::cvtColor(one, hsv, cv::COLOR_RGB2HSV);
  auto in = [&](const cv::Scalar& lo, const cv::Scalar& hi) {
    for (int c = 0; c < 3; ++c) {
      if (hsv_px[c] < lo[c] || hsv_px[c] > hi[c]) return false;
    }
    return true;
  };
  uint32_t bits = 0;
  for (size_t i = 0; i < ranges_.size(); ++i) {
    const HueRange& r = ranges_[i];
    if (in(r.lo1, r.hi1) || (r.two && in(r.lo2, r.hi2))) bits |= uint32_t{1} << i;
  }
  return bits;
}

}  // namespace bioforage::agent
