#include "shaderlamps/blending/distance_field.h"

#include <algorithm>
#include <cstddef>
#include <iterator>

#include "shaderlamps/core/check.h"
#include "shaderlamps/core/vectorize.h"

namespace shaderlamps {

namespace {

constexpr uint32_t kAxial = 5, kDiagonal = 7;

// The sweeps work on padded images, (width + 2) x (height + 2) with a border of pixels
// without steps, so that no neighbour access needs a bound check: `cost` (integer path
// costs, kUnreached where none is known) and `steps` (the axial steps of the cells and the
// diagonal ones derived from them).
constexpr uint32_t kUnreached = 0x3fffffff;  // + kDiagonal still fits, and compares larger
enum StepBits : uint8_t {
  kRight = kStepRight,
  kLeft = kStepLeft,
  kDown = kStepDown,
  kUp = kStepUp,
  kDownRight = 16,
  kDownLeft = 32,
  kUpRight = 64,
  kUpLeft = 128,
};

// The padded row of steps from the padded axial steps (`axial`, `stride` per row; the
// rows above and below exist, on the border without steps): a diagonal where both of its
// L-shaped detours are open.
SL_VECTOR_CLONES
void DiagonalRow(const uint8_t* __restrict axial, size_t stride, int w, uint8_t* __restrict out) {
  static_assert(kRight == 1 && kLeft == 2 && kDown == 4 && kUp == 8);
  const uint8_t* above = axial - stride;
  const uint8_t* below = axial + stride;
  // Bit arithmetic on bytes (bit 0 right, 1 left, 2 down, 3 up), which vectorises.
  for (int x = 0; x < w; ++x) {
    const uint8_t c = axial[x], left = axial[x - 1], right = axial[x + 1], up = above[x],
                  down = below[x];
    const uint8_t down_right = DownRightStep(c, right, down);
    const uint8_t down_left =
        uint8_t(c >> 1) & uint8_t(c >> 2) & uint8_t(left >> 2) & uint8_t(down >> 1) & 1;
    const uint8_t up_right = c & uint8_t(c >> 3) & uint8_t(right >> 3) & up & 1;
    const uint8_t up_left =
        uint8_t(c >> 1) & uint8_t(c >> 3) & uint8_t(left >> 3) & uint8_t(up >> 1) & 1;
    out[x] = uint8_t(c | (down_right << 4) | (down_left << 5) | (up_right << 6) | (up_left << 7));
  }
}

// A row's axial steps and its sources' costs (0, else kUnreached).
SL_VECTOR_CLONES
void SetUpRow(const uint8_t* __restrict cells, int w, uint8_t* __restrict axial,
              uint32_t* __restrict cost) {
  for (int x = 0; x < w; ++x) {
    axial[x] = cells[x] & (kRight | kLeft | kDown | kUp);
    cost[x] = (cells[x] & kSourceCell) ? 0u : kUnreached;
  }
}

// One row of a sweep, pixels [begin, end) of the padded row at `cost`: the steps from the
// row before (`from`: the row above in a forward pass, below in a backward one) with bits
// `vertical`, `diagonal_minus` (from x - 1) and `diagonal_plus` (from x + 1). Returns whether
// any cost fell.
SL_VECTOR_CLONES
bool VerticalSteps(uint32_t* __restrict cost, const uint32_t* __restrict from,
                   const uint8_t* __restrict steps, int begin, int end, uint8_t vertical,
                   uint8_t diagonal_minus, uint8_t diagonal_plus) {
  uint32_t fell = 0;
  for (int x = begin; x < end; ++x) {
    const uint8_t s = steps[x];
    const uint32_t straight = from[x] + kAxial, minus = from[x - 1] + kDiagonal,
                   plus = from[x + 1] + kDiagonal;
    const uint32_t a = (s & vertical) ? straight : kUnreached;
    const uint32_t b = (s & diagonal_minus) ? minus : kUnreached;
    const uint32_t c = (s & diagonal_plus) ? plus : kUnreached;
    const uint32_t old = cost[x];
    const uint32_t best = std::min(std::min(old, a), std::min(b, c));
    fell |= old ^ best;
    cost[x] = best;
  }
  return fell != 0;
}
// Then the steps along the row, from x - 1 (forward, step bit kLeft) or from x + 1
// (backward, kRight): a running minimum, each pixel's waiting on the one before. The span
// is cut into four pieces scanned together, each as if nothing entered it from outside;
// then each piece's start takes the minimum carried over from the finished piece before
// it, as far as the carry still lowers a cost (beyond that it cannot: within a piece, a
// cost is at most its predecessor's + kAxial where the step is open).
template <bool kForward>
bool StepsAlong(uint32_t* __restrict cost, const uint8_t* __restrict steps, int begin, int end) {
  constexpr uint8_t kFrom = kForward ? kLeft : kRight;
  const int n = end - begin;
  // The i-th pixel of the scan.
  auto at = [&](int i) { return kForward ? begin + i : end - 1 - i; };
  constexpr int kPieces = 4;
  const int piece = n / kPieces;
  uint32_t fell = 0;
  uint32_t run[kPieces];
  for (uint32_t& r : run) r = kUnreached;
  auto relax = [&](int x, uint32_t& r) {
    const uint32_t via = (steps[x] & kFrom) ? r + kAxial : kUnreached;
    const uint32_t old = cost[x];
    r = std::min(old, via);
    fell |= old ^ r;
    cost[x] = r;
  };
  for (int i = 0; i < piece; ++i) {
    for (int k = 0; k < kPieces; ++k) relax(at(k * piece + i), run[k]);
  }
  for (int i = kPieces * piece; i < n; ++i)
    relax(at(i), run[kPieces - 1]);  // the last piece's rest
  for (int k = 1; k < kPieces; ++k) {
    uint32_t carry = cost[at(k * piece - 1)];
    for (int i = k * piece; i < n; ++i) {
      const int x = at(i);
      if (!(steps[x] & kFrom) || carry + kAxial >= cost[x]) break;
      carry += kAxial;
      cost[x] = carry;
      fell = 1;
    }
  }
  return fell != 0;
}

// The distances of a row from its costs.
SL_VECTOR_CLONES
void DistanceRow(const uint32_t* __restrict cost, int w, float* __restrict distance) {
  for (int x = 0; x < w; ++x)
    distance[x] = cost[x] >= kUnreached ? kUnreachableDistance : float(cost[x]) / float(kAxial);
}

// The padded images of `cells` in `ws`: the steps (axial and diagonal), the costs of the
// sources (0, else kUnreached) and each row's span of cells with content.
void SetUpPadded(int width, int height, const uint8_t* cells, ObstacleDistanceWorkspace& ws) {
  const int w = width, h = height;
  const size_t stride = size_t(w) + 2;
  const size_t padded_size = stride * (size_t(h) + 2);
  // Only the borders are set here; SetUpRow writes the rest (no pass over all the memory
  // twice).
  ws.cost.resize(padded_size);
  ws.axial_steps.resize(padded_size);
  ws.steps.resize(padded_size);
  for (std::vector<uint8_t>* steps : {&ws.axial_steps, &ws.steps}) {
    std::fill_n(steps->begin(), stride, uint8_t(0));
    std::fill_n(steps->end() - ptrdiff_t(stride), stride, uint8_t(0));
  }
  std::fill_n(ws.cost.begin(), stride, kUnreached);
  std::fill_n(ws.cost.end() - ptrdiff_t(stride), stride, kUnreached);
  ws.span_begin.assign(h, 0);
  ws.span_end.assign(h, 0);
  // Per row: the padded axial steps, the costs of the sources, the span of cells with
  // content; then the diagonal steps.
  for (int y = 0; y < h; ++y) {
    const uint8_t* row = cells + size_t(y) * w;
    const size_t padded = (size_t(y) + 1) * stride + 1;
    for (std::vector<uint8_t>* steps : {&ws.axial_steps, &ws.steps})
      (*steps)[padded - 1] = (*steps)[padded + w] = 0;
    ws.cost[padded - 1] = ws.cost[padded + w] = kUnreached;
    SetUpRow(row, w, ws.axial_steps.data() + padded, ws.cost.data() + padded);
    const auto nonzero = [](uint8_t c) { return c != 0; };
    const uint8_t* first = std::find_if(row, row + w, nonzero);
    if (first == row + w) continue;
    const uint8_t* last = std::find_if(std::make_reverse_iterator(row + w),
                                       std::make_reverse_iterator(first), nonzero)
                              .base();
    ws.span_begin[y] = int(first - row);
    ws.span_end[y] = int(last - row);
  }
  for (int y = 0; y < h; ++y) {
    const size_t padded = (size_t(y) + 1) * stride + 1;
    DiagonalRow(ws.axial_steps.data() + padded, stride, w, ws.steps.data() + padded);
  }
}

// Raster sweeps until no cost falls; false (the result unfinished) if they would process
// more than max_rows_per_row rows per row with content.
//
// Why they are exact: a forward pass over row y relaxes every step into its pixels from row
// y - 1 and from the left, a backward pass those from row y + 1 and from the right, so
// together every step; a cost only falls to the length of some path; and once no step can
// lower a cost, the costs are the shortest paths' (Bellman-Ford's fixed point). A row needs
// a pass again only where a cost that its steps start from has fallen since: a fall in row
// y in a forward pass concerns the next row of this pass (y + 1) and, for the backward
// pass, rows y and y - 1 (whose steps down start in row y); likewise the other way round.
bool SolveBySweeps(int width, int height, ObstacleDistanceWorkspace& ws, int max_rows_per_row,
                   ObstacleDistanceReport* report) {
  const int w = width, h = height;
  const size_t stride = size_t(w) + 2;
  size_t rows_with_content = 0;
  for (int y = 0; y < h; ++y) rows_with_content += ws.span_begin[y] < ws.span_end[y];
  const size_t max_rows = size_t(max_rows_per_row) * rows_with_content;
  ws.dirty_forward.assign(h, 1);
  ws.dirty_backward.assign(h, 1);
  size_t rows = 0;
  for (bool forward = true;; forward = !forward) {
    std::vector<uint8_t>& dirty = forward ? ws.dirty_forward : ws.dirty_backward;
    std::vector<uint8_t>& other = forward ? ws.dirty_backward : ws.dirty_forward;
    if (std::find(dirty.begin(), dirty.end(), uint8_t(1)) == dirty.end()) break;
    ++report->passes;
    bool previous_fell = false;
    for (int k = 0; k < h; ++k) {
      const int y = forward ? k : h - 1 - k;
      if (!(dirty[y] || previous_fell) || ws.span_begin[y] == ws.span_end[y]) {
        dirty[y] = 0;
        previous_fell = false;
        continue;
      }
      if (++rows > max_rows) {
        report->rows_processed = rows - 1;
        return false;
      }
      dirty[y] = 0;
      uint32_t* cost = ws.cost.data() + (size_t(y) + 1) * stride + 1;
      const uint8_t* steps = ws.steps.data() + (size_t(y) + 1) * stride + 1;
      const int begin = ws.span_begin[y], end = ws.span_end[y];
      bool fell;
      if (forward) {
        fell = VerticalSteps(cost, cost - stride, steps, begin, end, kUp, kUpLeft, kUpRight);
        fell = StepsAlong<true>(cost, steps, begin, end) || fell;
      } else {
        fell = VerticalSteps(cost, cost + stride, steps, begin, end, kDown, kDownLeft, kDownRight);
        fell = StepsAlong<false>(cost, steps, begin, end) || fell;
      }
      if (fell) {
        other[y] = 1;
        // The other pass's steps from row y: along it, and into the row before it there.
        const int before = forward ? y - 1 : y + 1;
        if (before >= 0 && before < h) other[before] = 1;
      }
      previous_fell = fell;
    }
  }
  report->rows_processed = rows;
  return true;
}

// Dial's algorithm on the padded images of SetUpPadded (ws.cost: the sources' 0, kUnreached
// elsewhere): a ring of kDiagonal + 1 buckets holds every tentative cost in
// [current, current + kDiagonal]. Exact for any graph; the sweeps' fallback.
void SolveByDial(int width, int height, ObstacleDistanceWorkspace& ws) {
  const ptrdiff_t stride = ptrdiff_t(width) + 2;
  constexpr uint32_t kRing = kDiagonal + 1;
  static_assert(sizeof(ws.buckets) / sizeof(ws.buckets[0]) == kRing);
  static_assert(kRight == 1 && kLeft == 2 && kDown == 4 && kUp == 8 && kDownRight == 16 &&
                kDownLeft == 32 && kUpRight == 64 && kUpLeft == 128);
  // Step bit k leads to the pixel offset[k] away, at cost step_cost[k].
  const ptrdiff_t offset[8] = {1, -1, stride, -stride, stride + 1, stride - 1, 1 - stride, -1 - stride};
  constexpr uint32_t step_cost[8] = {kAxial, kAxial, kAxial, kAxial, kDiagonal, kDiagonal, kDiagonal, kDiagonal};
  for (auto& bucket : ws.buckets) bucket.clear();
  uint32_t* cost = ws.cost.data();
  const uint8_t* steps = ws.steps.data();
  // Only sources with a step to a non-source start the search: every other pixel is reached
  // first from one of those (a diagonal from an inner source costs more than the axial step
  // from the source beside it).
  size_t pending = 0;
  for (int y = 0; y < height; ++y) {
    for (ptrdiff_t i = (y + 1) * stride + 1, end = i + width; i < end; ++i) {
      if (cost[i] != 0) continue;
      for (int k = 0; k < 4; ++k) {
        if (((steps[i] >> k) & 1) && cost[i + offset[k]] != 0) {
          ws.buckets[0].push_back(static_cast<uint32_t>(i));
          ++pending;
          break;
        }
      }
    }
  }
  for (uint32_t current = 0; pending > 0; ++current) {
    std::vector<uint32_t>& bucket = ws.buckets[current % kRing];
    for (size_t b = 0; b < bucket.size(); ++b) {
      const uint32_t i = bucket[b];
      --pending;
      // Stale entries (the pixel was reached more cheaply since) are skipped.
      if (cost[i] != current) continue;
      const uint8_t s = steps[i];
      for (int k = 0; k < 8; ++k) {
        if (!((s >> k) & 1)) continue;
        const size_t j = size_t(ptrdiff_t(i) + offset[k]);
        const uint32_t c = current + step_cost[k];
        if (c < cost[j]) {
          cost[j] = c;
          ws.buckets[c % kRing].push_back(static_cast<uint32_t>(j));
          ++pending;
        }
      }
    }
    bucket.clear();
  }
}

// The sources' costs again (0, else kUnreached), from `cells`, where the sweeps left theirs.
void ResetCosts(int width, int height, const uint8_t* cells, ObstacleDistanceWorkspace& ws) {
  const size_t stride = size_t(width) + 2;
  for (int y = 0; y < height; ++y) {
    const uint8_t* row = cells + size_t(y) * width;
    uint32_t* cost = ws.cost.data() + (size_t(y) + 1) * stride + 1;
    for (int x = 0; x < width; ++x) cost[x] = (row[x] & kSourceCell) ? 0u : kUnreached;
  }
}

}  // namespace

void ComputeObstacleDistance(int width, int height, const uint8_t* cells, float* distance,
                             ObstacleDistanceWorkspace* workspace,
                             const ObstacleDistanceOptions& options,
                             ObstacleDistanceReport* report) {
  SL_CHECK(width >= 0 && height >= 0);
  SL_CHECK(options.max_sweep_rows_per_row >= 0);
  ObstacleDistanceWorkspace local;
  ObstacleDistanceWorkspace& ws = workspace != nullptr ? *workspace : local;
  ObstacleDistanceReport local_report;
  ObstacleDistanceReport& r = report != nullptr ? *report : local_report;
  r = ObstacleDistanceReport();
  SetUpPadded(width, height, cells, ws);
  const bool swept = options.max_sweep_rows_per_row > 0 &&
                     SolveBySweeps(width, height, ws, options.max_sweep_rows_per_row, &r);
  if (!swept) {
    if (options.max_sweep_rows_per_row > 0) ResetCosts(width, height, cells, ws);
    r.dial = true;
    SolveByDial(width, height, ws);
  }
  const size_t stride = size_t(width) + 2;
  for (int y = 0; y < height; ++y) {
    DistanceRow(ws.cost.data() + (size_t(y) + 1) * stride + 1, width, distance + size_t(y) * width);
  }
}

std::vector<uint8_t> MakeObstacleCells(int width, int height, const std::vector<uint8_t>& source,
                                       const std::vector<uint8_t>& region,
                                       const std::vector<uint8_t>& blocked_right,
                                       const std::vector<uint8_t>& blocked_down) {
  const size_t n = size_t(width) * height;
  SL_CHECK(source.size() == n && region.size() == n && blocked_right.size() == n &&
           blocked_down.size() == n);
  std::vector<uint8_t> cells(n, 0);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const size_t i = size_t(y) * width + x;
      if (!region[i]) continue;
      uint8_t bits = source[i] ? kSourceCell : 0;
      if (x + 1 < width && region[i + 1] && !blocked_right[i]) bits |= kStepRight;
      if (x > 0 && region[i - 1] && !blocked_right[i - 1]) bits |= kStepLeft;
      if (y + 1 < height && region[i + width] && !blocked_down[i]) bits |= kStepDown;
      if (y > 0 && region[i - width] && !blocked_down[i - width]) bits |= kStepUp;
      cells[i] = bits;
    }
  }
  return cells;
}

std::vector<float> ComputeObstacleDistance(
    int width, int height, const std::vector<uint8_t>& source, const std::vector<uint8_t>& region,
    const std::vector<uint8_t>& blocked_right, const std::vector<uint8_t>& blocked_down,
    const ObstacleDistanceOptions& options, ObstacleDistanceReport* report) {
  const std::vector<uint8_t> cells =
      MakeObstacleCells(width, height, source, region, blocked_right, blocked_down);
  std::vector<float> distance(cells.size());
  ComputeObstacleDistance(width, height, cells.data(), distance.data(), nullptr, options, report);
  return distance;
}

}  // namespace shaderlamps
