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
  // The frame's bytes, wrapped without a copy (cvtColor only reads them).
  const cv::Mat rgb(h, w, CV_8UC3, const_cast<uint8_t*>(frame.rgb.data()));
  cv::cvtColor(rgb, hsv_, cv::COLOR_RGB2HSV);
  // Left, centre and right thirds: [0, b1), [b1, w - b1), [w - b1, w), symmetric.
  const int b1 = (w + 1) / 3;
  const int bounds[4] = {0, b1, w - b1, w};
  for (size_t i = 0; i < n; ++i) {
    const HueRange& r = ranges_[i];
    cv::Mat& mask = masks_[i];
    cv::inRange(hsv_, r.lo1, r.hi1, mask);
    if (r.two) {
      cv::inRange(hsv_, r.lo2, r.hi2, second_);
      cv::bitwise_or(mask, second_, mask);
    }
    if (cv::countNonZero(mask) == 0) continue;
    // Blobs: 8-connected components; those below min_blob_px are noise and are erased.
    const int labels =
        cv::connectedComponentsWithStats(mask, labels_, stats_, centroids_, 8, CV_32S);
    int kept = 0;
    bool erase = false;
    for (int l = 1; l < labels; ++l) {
      if (stats_.at<int>(l, cv::CC_STAT_AREA) >= p_.min_blob_px) {
        ++kept;
      } else {
        erase = true;
      }
    }
    if (erase) {
      for (int y = 0; y < h; ++y) {
        const int* lab = labels_.ptr<int>(y);
        uint8_t* m = mask.ptr<uint8_t>(y);
        for (int x = 0; x < w; ++x) {
          if (m[x] && stats_.at<int>(lab[x], cv::CC_STAT_AREA) < p_.min_blob_px) m[x] = 0;
        }
      }
    }
    out->blobs[i] = kept;
    for (int x = 0; x < 3; ++x) {
      const int px =
          bounds[x + 1] > bounds[x]
              ? cv::countNonZero(mask(cv::Rect(bounds[x], 0, bounds[x + 1] - bounds[x], h)))
              : 0;
      out->pixels[i][x] = px;
      out->vision[i][x] = std::min(1.0, px / p_.saturation_px);
    }
  }
}

}  // namespace bioforage::agent
