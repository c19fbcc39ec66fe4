#include "world/raster.h"

#include <algorithm>
#include <cassert>
#include <cstdlib>
#include <utility>

namespace bioforage::world {
namespace {

constexpr int kXyShift = 16;  // fraction bits of the edges' fixed point
constexpr int64_t kXyOne = int64_t{1} << kXyShift;
constexpr int64_t kXyHalf = kXyOne >> 1;

// Where (x, y) lies against [0, right] x [0, bottom]: bit 0 left, 1 right, 2 above, 3 below.
int Outcode(int64_t x, int64_t y, int64_t right, int64_t bottom) {
  return (x < 0) + (x > right) * 2 + (y < 0) * 4 + (y > bottom) * 8;
}

// Clips the segment (x1, y1) - (x2, y2) to [0, right] x [0, bottom]; false if nothing of it is
// left. As OpenCV's clipLine: each end outside is moved once onto the horizontal border it lies
// beyond, then, if still outside, onto the vertical one, with truncating integer divisions
// (the second end's move uses the first end's new position).
bool ClipSegment(int64_t right, int64_t bottom, int64_t* x1, int64_t* y1, int64_t* x2,
                 int64_t* y2) {
  int c1 = Outcode(*x1, *y1, right, bottom);
  int c2 = Outcode(*x2, *y2, right, bottom);
  if ((c1 & c2) != 0 || (c1 | c2) == 0) return (c1 | c2) == 0;
  if (c1 & 12) {
    const int64_t a = c1 < 8 ? 0 : bottom;
    *x1 += (a - *y1) * (*x2 - *x1) / (*y2 - *y1);
    *y1 = a;
    c1 = (*x1 < 0) + (*x1 > right) * 2;
  }
  if (c2 & 12) {
    const int64_t a = c2 < 8 ? 0 : bottom;
    *x2 += (a - *y2) * (*x2 - *x1) / (*y2 - *y1);
    *y2 = a;
    c2 = (*x2 < 0) + (*x2 > right) * 2;
  }
  if ((c1 & c2) == 0 && (c1 | c2) != 0) {
    if (c1) {
      const int64_t a = c1 == 1 ? 0 : right;
      *y1 += (a - *x1) * (*y2 - *y1) / (*x2 - *x1);
      *x1 = a;
      c1 = 0;
    }
    if (c2) {
      const int64_t a = c2 == 1 ? 0 : right;
      *y2 += (a - *x2) * (*y2 - *y1) / (*x2 - *x1);
      *x2 = a;
      c2 = 0;
    }
  }
  return (c1 | c2) == 0;
}

// One side of the polygon during the scanline fill: it runs from vertex `idx`'s predecessor
// (in direction `di`) down to vertex `idx`, whose row is `end_row`; x at the current row.
struct ScanEdge {
  int idx, di;
  int64_t x, dx;  // 16-bit fixed point, dx per row
  int end_row;
};

}  // namespace

void RgbRaster::Put(int64_t x, int64_t y, const std::array<uint8_t, 3>& c) {
  if (x < 0 || x >= width_ || y < 0 || y >= height_) return;
  uint8_t* p = rgb_ + 3 * (y * width_ + x);
  p[0] = c[0];
  p[1] = c[1];
  p[2] = c[2];
}

void RgbRaster::Span(int y, int x0, int x1, const std::array<uint8_t, 3>& c) {
  for (uint8_t *p = rgb_ + 3 * (static_cast<int64_t>(y) * width_ + x0),
               *end = rgb_ + 3 * (static_cast<int64_t>(y) * width_ + x1 + 1);
       p < end; p += 3) {
    p[0] = c[0];
    p[1] = c[1];
    p[2] = c[2];
  }
}

void RgbRaster::Line(int64_t x1, int64_t y1, int64_t x2, int64_t y2,
                     const std::array<uint8_t, 3>& c) {
  const int64_t right = (static_cast<int64_t>(width_) << kXyShift) - 1;
  const int64_t bottom = (static_cast<int64_t>(height_) << kXyShift) - 1;
  if (!ClipSegment(right, bottom, &x1, &y1, &x2, &y2)) return;
  const int64_t ax = std::abs(x2 - x1), ay = std::abs(y2 - y1);
  const bool x_major = ax > ay;
  // Steps from the end with the smaller major coordinate; the other end's pixel comes first.
  if (x_major ? x2 < x1 : y2 < y1) {
    std::swap(x1, x2);
    std::swap(y1, y2);
  }
  Put((x2 + kXyHalf) >> kXyShift, (y2 + kXyHalf) >> kXyShift, c);
  if (x_major) {
    const int64_t step = ((y2 - y1) * kXyOne) / (ax | 1);
    int64_t x = (x1 + kXyHalf) >> kXyShift, y = y1 + kXyHalf;
    for (int64_t count = (x2 - x1) >> kXyShift; count >= 0; --count, ++x, y += step) {
      Put(x, y >> kXyShift, c);
    }
  } else {
    const int64_t step = ((x2 - x1) * kXyOne) / (ay | 1);
    int64_t x = x1 + kXyHalf, y = (y1 + kXyHalf) >> kXyShift;
    for (int64_t count = (y2 - y1) >> kXyShift; count >= 0; --count, x += step, ++y) {
      Put(x >> kXyShift, y, c);
    }
  }
}

void RgbRaster::Outline(const FixedPoint* pts, int n, int shift, const std::array<uint8_t, 3>& c) {
  assert(1 <= shift && shift <= kXyShift);
  if (pts == nullptr || n <= 0) return;
  const int up = kXyShift - shift;
  FixedPoint prev = pts[n - 1];
  for (int i = 0; i < n; ++i) {
    Line(static_cast<int64_t>(prev.x) << up, static_cast<int64_t>(prev.y) << up,
         static_cast<int64_t>(pts[i].x) << up, static_cast<int64_t>(pts[i].y) << up, c);
    prev = pts[i];
  }
}

void RgbRaster::FillConvex(const FixedPoint* pts, int n, int shift,
                           const std::array<uint8_t, 3>& c) {
  if (pts == nullptr || n <= 0) return;
  Outline(pts, n, shift, c);  // the edges, drawn first as OpenCV does
  const int up = kXyShift - shift;
  const int64_t delta = (int64_t{1} << shift) >> 1;  // rounds a vertex to its pixel row
  int top = 0;
  int64_t xmin = pts[0].x, xmax = pts[0].x, ymin = pts[0].y, ymax = pts[0].y;
  for (int i = 0; i < n; ++i) {
    if (pts[i].y < ymin) {
      ymin = pts[i].y;
      top = i;
    }
    ymax = std::max<int64_t>(ymax, pts[i].y);
    xmax = std::max<int64_t>(xmax, pts[i].x);
    xmin = std::min<int64_t>(xmin, pts[i].x);
  }
  xmin = (xmin + delta) >> shift;
  xmax = (xmax + delta) >> shift;
  ymin = (ymin + delta) >> shift;
  ymax = (ymax + delta) >> shift;
  if (n < 3 || xmax < 0 || ymax < 0 || xmin >= width_ || ymin >= height_) return;
  const int last_row = static_cast<int>(std::min<int64_t>(ymax, height_ - 1));

  // Two edges walk down from the top vertex, one each way round; `edges` counts the polygon's
  // edges not yet taken, shared by both, and the fill ends when none is left.
  ScanEdge edge[2] = {{top, 1, -kXyOne, 0, static_cast<int>(ymin)},
                      {top, n - 1, -kXyOne, 0, static_cast<int>(ymin)}};
  int edges = n;
  int y = static_cast<int>(ymin);
  do {
    for (ScanEdge& e : edge) {
      if (y < e.end_row) continue;
      int from = e.idx, to = from + e.di;
      if (to >= n) to -= n;
      while (edges-- > 0) {
        const int end_row = static_cast<int>((pts[to].y + delta) >> shift);
        if (end_row > y) {
          const int64_t xs = static_cast<int64_t>(pts[from].x) << up;
          const int64_t xe = static_cast<int64_t>(pts[to].x) << up;
          e = {to, e.di, xs, ((xe - xs) * 2 + (end_row - y)) / (2 * (end_row - y)), end_row};
          break;
        }
        from = to;
        to += e.di;
        if (to >= n) to -= n;
      }
    }
    if (edges < 0) break;
    if (y >= 0) {
      const bool swapped = edge[0].x > edge[1].x;
      int x0 = static_cast<int>((edge[swapped ? 1 : 0].x + kXyHalf) >> kXyShift);
      int x1 = static_cast<int>((edge[swapped ? 0 : 1].x + kXyHalf) >> kXyShift);
      if (x1 >= 0 && x0 < width_) Span(y, std::max(x0, 0), std::min(x1, width_ - 1), c);
    }
    edge[0].x += edge[0].dx;
    edge[1].x += edge[1].dx;
  } while (++y <= last_row);
}

}  // namespace bioforage::world
