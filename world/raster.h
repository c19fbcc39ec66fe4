// Filling and outlining convex polygons in an RGB image without allocating: the camera's
// painter (world/camera.cc). Pixel for pixel the same as OpenCV 4.6's cv::fillConvexPoly and
// cv::polylines (closed, thickness 1) with cv::LINE_8 and a sub-pixel shift of 1 to 16 bits
// on a CV_8UC3 image, which copy their points into a std::vector on every call
// (tests/unit/world/raster_test.cc compares the two on random polygons).
//
// The rules, after OpenCV's drawing code: a point is fixed point with `shift` fraction bits and
// pixel centres at integer coordinates. Each edge is drawn as a line stepping one pixel at a
// time along its major axis from the edge's first end in 16-bit fixed point (the edge clipped
// to the image first), plus the pixel nearest its other end. The inside is filled scanline by
// scanline between the two edges that cross the row, each edge's x moving by its slope per row,
// rounded to the nearest pixel.
#ifndef BIOFORAGE_WORLD_RASTER_H_
#define BIOFORAGE_WORLD_RASTER_H_

#include <array>
#include <cstdint>

namespace bioforage::world {

// A vertex in fixed point: pixel (i, j) has its centre at (i << shift, j << shift).
struct FixedPoint {
  int x, y;
};

// A view of an image, 3 bytes per pixel, rows top first without padding; it does not own the
// pixels. Thread-compatible.
class RgbRaster {
 public:
  RgbRaster(uint8_t* rgb, int width, int height) : rgb_(rgb), width_(width), height_(height) {}

  int width() const { return width_; }
  int height() const { return height_; }

  // Fills the convex polygon pts[0 .. n-1] (fixed point, `shift` fraction bits, 1 <= shift <=
  // 16), its edges included, in colour c; vertices may lie outside the image. As
  // cv::fillConvexPoly(img, pts, n, c, cv::LINE_8, shift).
  void FillConvex(const FixedPoint* pts, int n, int shift, const std::array<uint8_t, 3>& c);

  // Draws the closed boundary of pts[0 .. n-1], one pixel wide. As
  // cv::polylines(img, &pts, &n, 1, true, c, 1, cv::LINE_8, shift).
  void Outline(const FixedPoint* pts, int n, int shift, const std::array<uint8_t, 3>& c);

 private:
  // An edge from (x0, y0) to (x1, y1), in 16-bit fixed point.
  void Line(int64_t x0, int64_t y0, int64_t x1, int64_t y1, const std::array<uint8_t, 3>& c);
  void Put(int64_t x, int64_t y, const std::array<uint8_t, 3>& c);
  // Pixels x0 .. x1 (inclusive, inside the image) of row y.
  void Span(int y, int x0, int x1, const std::array<uint8_t, 3>& c);

  uint8_t* rgb_;
  int width_, height_;
};

}  // namespace bioforage::world

#endif  // BIOFORAGE_WORLD_RASTER_H_
