// Single-spot detection on 2 x 2 sums. See spot.hpp.
#include "mimic/grid_calibration/spot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

namespace mimic::grid_calibration {

const char* to_string(SpotStatus s) {
  switch (s) {
    case SpotStatus::found:
      return "found";
    case SpotStatus::none:
      return "no spot";
    case SpotStatus::ambiguous:
      return "two candidates";
    case SpotStatus::at_border:
      return "at the image border";
    case SpotStatus::flooded:
      return "flooded image";
  }
  return "?";
}

namespace {

// Brightness per pixel (sum of the channels), as float.
cv::Mat brightness(const Image& image) {
  const int ch = channels(image.format);
  cv::Mat b(image.height, image.width, CV_32F);
  for (int y = 0; y < image.height; ++y) {
    const uint8_t* row = image.row(y);
    float* out = b.ptr<float>(y);
    for (int x = 0; x < image.width; ++x) {
      int s = 0;
      for (int k = 0; k < ch; ++k) s += row[x * ch + k];
      out[x] = static_cast<float>(s);
    }
  }
  return b;
}

struct Component {
  double flux = 0.0;
  cv::Rect box;
  int label = 0;
};

// L(x, y) = sum of the 2 x 2 cell with top-left (x, y); it sits at (x + 0.5, y + 0.5).
cv::Mat cell_sums(const cv::Mat& b) {
  return b(cv::Rect(0, 0, b.cols - 1, b.rows - 1)) + b(cv::Rect(1, 0, b.cols - 1, b.rows - 1)) +
         b(cv::Rect(0, 1, b.cols - 1, b.rows - 1)) + b(cv::Rect(1, 1, b.cols - 1, b.rows - 1));
}

struct Background {
  double level = 0.0, noise = 0.0;
};

// Background and noise from a sample of every third cell: median, and 1.4826 x MAD (robust
// against the spot and against hot pixels).
Background background_of(const cv::Mat& L) {
  std::vector<float> sample;
  sample.reserve(static_cast<size_t>(L.total() / 9 + 1));
  for (int y = 0; y < L.rows; y += 3)
    for (int x = 0; x < L.cols; x += 3) sample.push_back(L.at<float>(y, x));
  auto mid = sample.begin() + static_cast<std::ptrdiff_t>(sample.size() / 2);
  std::nth_element(sample.begin(), mid, sample.end());
  Background bg;
  bg.level = *mid;
  for (auto& v : sample) v = std::abs(v - static_cast<float>(bg.level));
  std::nth_element(sample.begin(), mid, sample.end());
  bg.noise = 1.4826 * *mid;
  return bg;
}

// The connected components of `mask` within the area limits, brightest first.
std::vector<Component> components(const cv::Mat& mask, const cv::Mat& L, double bg,
                                  const SpotOptions& o, cv::Mat& labels) {
  cv::Mat stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<Component> comps;
  for (int i = 1; i < n; ++i) {
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area < o.min_area_px || area > o.max_area_px) continue;
    Component c;
    c.label = i;
    c.box = cv::Rect(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                     stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
    for (int y = c.box.y; y < c.box.y + c.box.height; ++y)
      for (int x = c.box.x; x < c.box.x + c.box.width; ++x)
        if (labels.at<int>(y, x) == i) c.flux += L.at<float>(y, x) - bg;
    comps.push_back(c);
  }
  std::sort(comps.begin(), comps.end(),
            [](const Component& a, const Component& b) { return a.flux > b.flux; });
  return comps;
}

// Light-weighted centroid over the component's box grown by 3 px (the spot's tails below the
// threshold carry light too; signed weights keep the noise unbiased). False: no light.
bool centroid(const Component& best, const cv::Mat& L, const cv::Mat& labels, double bg,
              Eigen::Vector2d* pixel) {
  const cv::Rect window =
      cv::Rect(best.box.x - 3, best.box.y - 3, best.box.width + 6, best.box.height + 6) &
      cv::Rect(0, 0, L.cols, L.rows);
  double sw = 0.0, su = 0.0, sv = 0.0;
  for (int y = window.y; y < window.y + window.height; ++y)
    for (int x = window.x; x < window.x + window.width; ++x) {
      const int lab = labels.at<int>(y, x);
      if (lab != 0 && lab != best.label) continue;  // another cluster's light
      const double w = L.at<float>(y, x) - bg;
      sw += w;
      su += w * x;
      sv += w * y;
    }
  if (!(sw > 0.0)) return false;
  *pixel = Eigen::Vector2d(su / sw + 0.5, sv / sw + 0.5);
  return true;
}

std::string ambiguity_text(const Component& a, const Component& b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "spots near (%d, %d) and (%d, %d), light ratio %.2f",
                a.box.x + a.box.width / 2, a.box.y + a.box.height / 2, b.box.x + b.box.width / 2,
                b.box.y + b.box.height / 2, b.flux / a.flux);
  return buf;
}

}  // namespace

Spot find_single_spot(const Image& image, const SpotOptions& o) {
  Spot s;
  if (image.empty() || image.width < 4 || image.height < 4) {
    s.detail = "empty image";
    return s;
  }
  const cv::Mat L = cell_sums(brightness(image));
  const Background bg = background_of(L);
  const double threshold = bg.level + std::max(o.threshold_dn, 6.0 * bg.noise);
  const cv::Mat mask = L > threshold;
  if (cv::countNonZero(mask) > static_cast<int>(L.total() / 10)) {
    s.status = SpotStatus::flooded;
    s.detail = "more than 10 % of the image is above the threshold";
    return s;
  }
  cv::Mat labels;
  const std::vector<Component> comps = components(mask, L, bg.level, o, labels);
  s.candidates = static_cast<int>(comps.size());
  if (comps.empty()) {
    s.detail = "nothing above " + std::to_string(static_cast<int>(threshold)) + " DN (2x2 sum)";
    return s;
  }
  const Component& best = comps.front();
  if (comps.size() > 1 && comps[1].flux >= o.ambiguity_ratio * best.flux) {
    s.status = SpotStatus::ambiguous;
    s.detail = ambiguity_text(best, comps[1]);
    return s;
  }
  if (best.box.x < o.border_px || best.box.y < o.border_px ||
      best.box.x + best.box.width > L.cols - o.border_px ||
      best.box.y + best.box.height > L.rows - o.border_px) {
    s.status = SpotStatus::at_border;
    s.detail = "the spot is clipped by the image border";
    return s;
  }
  if (!centroid(best, L, labels, bg.level, &s.pixel)) {
    s.detail = "no light above the background in the spot window";
    return s;
  }
  s.status = SpotStatus::found;
  s.flux = best.flux;
  return s;
}

}  // namespace mimic::grid_calibration
