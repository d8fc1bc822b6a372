#include "render/occlusion_cull.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace perigran::render {

namespace {

constexpr int T = kCellPixels;
constexpr int kBlockCells =
    8; // tiles per side of a block, which keeps the largest cover of its tiles

struct Projected {
  double x = 0, y = 0;     // centre in window pixels (x right, y up)
  double outer = 0;        // a radius in pixels that bounds the silhouette
  double near_depth = 0;   // d_c − r: distance of the sphere's nearest point along the view axis
  double centre_depth = 0; // d_c
  double radius = 0;       // r, in world units
  double distance = 0;     // D = |c − e| (perspective)
  double angular_radius = 0; // asin(r / D) (perspective)
  bool cullable = false;     // wholly in front of the eye (else always drawn whole)
};

// What one sphere can do in one tile, from the distances (in pixels) between the sphere's
// projected centre and the tile's nearest and farthest points.
struct TileBounds {
  bool touches = false; // some pixel of the tile may show the sphere
  double nearest = 0;   // no pixel of the tile shows the sphere nearer than this
  bool covers = false;  // every pixel of the tile shows the sphere (or something nearer)
  double farthest = 0;  // ... no farther than this
  // For tiles the silhouette only partly covers: pixels whose centres lie within touch_px of
  // the projected centre may show the sphere, those within cover_px do, none farther than
  // mask_farthest.
  double touch_px = 0, cover_px = 0, mask_farthest = 0;
};

// Orthographic: a pixel at ρ from the centre (in units) shows the surface at d_c − sqrt(r² − ρ²).
// `slack` (pixels) on each side stands for the GPU's rounding of a pixel's distance from a centre.
struct OrthographicBounds {
  double units_per_pixel, slack;
  TileBounds operator()(const Projected& q, double rho_near, double rho_far, int, int) const {
    TileBounds b;
    const double r2 = q.radius * q.radius;
    const double near = std::max(0.0, rho_near - slack) * units_per_pixel;
    if (near * near >= r2) return b;
    b.touches = true;
    b.nearest = q.centre_depth - std::sqrt(r2 - near * near);
    const double far = (rho_far + slack) * units_per_pixel;
    if (far * far < r2) {
      b.covers = true;
      b.farthest = q.centre_depth - std::sqrt(r2 - far * far);
    }
    const double r_px = q.radius / units_per_pixel;
    b.touch_px = r_px + slack, b.cover_px = r_px - slack;
    const double rho = std::min(rho_far, b.cover_px) * units_per_pixel;
    b.mask_farthest = q.centre_depth - std::sqrt(std::max(0.0, r2 - rho * rho));
    return b;
  }
};

// Perspective. A ray at angle φ off the view axis that passes at ℓ from the centre hits the
// sphere at P = Q − sqrt(r² − ℓ²) d, Q its closest approach; Q − c ⊥ d, so Q's depth is
// d_c ± ℓ sin φ and P's depth lies in
//   [d_c − ℓ sin φ − sqrt(r² − ℓ²),  d_c + ℓ sin φ − sqrt(r² − ℓ²) cos φ],
// with φ at most φ_t, the angle of the tile's corner farthest from the image centre.
// ℓ = D sin α, α the angle between the ray and the eye→centre line. Lines of the image are great
// circles of directions, along which the angle grows by between cos²φ / f and 1 / f per pixel
// (f the focal length in pixels, φ at most the larger of φ_t and the centre's angle φ_c):
// α ∈ [δ_near cos²(max(φ_t, φ_c)) / f, δ_far / f].
struct PerspectiveBounds {
  double focal, slack;
  double image_x, image_y; // the image centre, in window pixels
  int cols;
  std::vector<double> tile_tan2, tile_sin, tile_cos; // tan² φ_t, sin φ_t, cos φ_t per tile
  PerspectiveBounds(double f, double slack_pixels, int width, int height)
      : focal(f), slack(slack_pixels), image_x(0.5 * width), image_y(0.5 * height),
        cols((width + T - 1) / T) {
    const int rows = (height + T - 1) / T;
    tile_tan2.resize(std::size_t(cols) * rows);
    tile_sin.resize(tile_tan2.size());
    tile_cos.resize(tile_tan2.size());
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        const double dx = std::max(std::abs(c * T - image_x), std::abs((c + 1) * T - image_x)),
                     dy = std::max(std::abs(r * T - image_y), std::abs((r + 1) * T - image_y));
        const std::size_t t = std::size_t(r) * cols + c;
        tile_tan2[t] = (dx * dx + dy * dy) / (focal * focal);
        tile_cos[t] = 1.0 / std::sqrt(1.0 + tile_tan2[t]);
        tile_sin[t] = std::sqrt(tile_tan2[t]) * tile_cos[t];
      }
  }
  TileBounds operator()(const Projected& q, double rho_near, double rho_far, int c, int r) const {
    TileBounds b;
    const double radius = q.radius, r2 = radius * radius;
    const std::size_t t = std::size_t(r) * cols + c;
    const double tan2_tile = tile_tan2[t], sin_t = tile_sin[t], cos_t = tile_cos[t];
    const double dxc = q.x - image_x, dyc = q.y - image_y;
    const double tan2_path = std::max(tan2_tile, (dxc * dxc + dyc * dyc) / (focal * focal));
    const double alpha_near = std::max(0.0, rho_near - slack) / (focal * (1.0 + tan2_path));
    const double l_near = alpha_near >= M_PI / 2 ? q.distance : q.distance * std::sin(alpha_near);
    if (l_near >= radius) return b;
    b.touches = true;
    b.nearest =
        std::max(q.near_depth, q.centre_depth - l_near * sin_t - std::sqrt(r2 - l_near * l_near));
    const double alpha_far = (rho_far + slack) / focal;
    if (alpha_far < M_PI / 2) {
      const double l_far = q.distance * std::sin(alpha_far);
      if (l_far < radius) {
        b.covers = true;
        b.farthest = q.centre_depth + l_far * sin_t - std::sqrt(r2 - l_far * l_far) * cos_t;
      }
    }
    // A pixel δ from the projected centre is at most δ / f and at least δ cos² / f from the
    // centre's direction; the silhouette is the cone of half-angle asin(r / D).
    b.touch_px = focal * q.angular_radius * (1.0 + tan2_path) + slack;
    b.cover_px = focal * q.angular_radius - slack;
    b.mask_farthest = q.centre_depth + radius * sin_t;
    return b;
  }
};

// The pixels of tile (c, r) whose centres lie within `radius` pixels of (x, y): bit 8 py + px.
std::uint64_t disc_mask(double x, double y, double radius, int c, int r) {
  static_assert(T == 8, "a tile's pixels are the 64 bits of a mask");
  std::uint64_t mask = 0;
  if (radius <= 0) return mask;
  const double r2 = radius * radius;
  for (int py = 0; py < T; ++py) {
    const double dy = r * T + py + 0.5 - y;
    if (dy * dy > r2) continue;
    const double w = std::sqrt(r2 - dy * dy);
    const int lo = std::max(0, int(std::ceil(x - w - 0.5 - c * T))),
              hi = std::min(T - 1, int(std::floor(x + w - 0.5 - c * T)));
    if (lo > hi) continue;
    const std::uint64_t bits = ((std::uint64_t(2) << hi) - 1) & ~((std::uint64_t(1) << lo) - 1);
    mask |= bits << (8 * py);
  }
  return mask;
}

// A run of tiles [c0, c1] of one tile row, open while equal runs follow in the next rows.
struct OpenRun {
  int c0, c1, y0;
};

// Each piece costs llvmpipe about as much as shading kPiecePixels more pixels (the ratio of a
// quad's cost to a shaded pixel's, measured on llvmpipe: docs/rendering.md), so a sphere's pieces
// become one rectangle around them when that shades fewer than kPiecePixels more pixels per piece
// saved.
constexpr double kPiecePixels = 32;

void merge_small_gaps(std::vector<SpherePiece>& pieces, std::size_t first) {
  const std::size_t n = pieces.size() - first;
  if (n < 2) return;
  SpherePiece all = pieces[first];
  double area = 0;
  for (std::size_t k = first; k < pieces.size(); ++k) {
    const SpherePiece& piece = pieces[k];
    all.x0 = std::min(all.x0, piece.x0), all.y0 = std::min(all.y0, piece.y0);
    all.x1 = std::max(all.x1, piece.x1), all.y1 = std::max(all.y1, piece.y1);
    area += double(piece.x1 - piece.x0) * (piece.y1 - piece.y0);
  }
  const double extra = double(all.x1 - all.x0) * (all.y1 - all.y0) - area;
  if (extra > kPiecePixels * double(n - 1)) return;
  pieces.resize(first);
  pieces.push_back(all);
}

template <class Bounds>
void cut_into_pieces(const std::vector<Projected>& p, const std::vector<std::uint32_t>& order,
                     int width, int height, double margin, const Bounds& bounds,
                     std::vector<SpherePiece>& pieces) {
  const int cols = (width + T - 1) / T, rows = (height + T - 1) / T;
  const int block_cols = (cols + kBlockCells - 1) / kBlockCells,
            block_rows = (rows + kBlockCells - 1) / kBlockCells;
  constexpr double inf = std::numeric_limits<double>::infinity();
  // covered[t]: every pixel of tile t shows a sphere already visited, nearer than this.
  // block_cover[b]: the largest covered[t] over the tiles of block b.
  std::vector<double> covered(std::size_t(cols) * rows, inf);
  std::vector<double> block_cover(std::size_t(block_cols) * block_rows, inf);
  std::vector<char> block_dirty(block_cover.size(), 0);
  // Tiles only partly covered: mask[t] of their pixels show spheres nearer than mask_depth[t]
  // (1-pixel resolution where silhouettes end: the end view's rims). whole[t]: the tile's pixels
  // that lie in the image.
  std::vector<std::uint64_t> mask(covered.size(), 0), whole(covered.size(), ~std::uint64_t(0));
  std::vector<double> mask_depth(covered.size(), inf);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const int w = std::min(T, width - c * T), h = std::min(T, height - r * T);
      if (w == T && h == T) continue;
      std::uint64_t m = 0;
      for (int py = 0; py < h; ++py)
        m |= ((std::uint64_t(1) << w) - 1) << (8 * py);
      whole[std::size_t(r) * cols + c] = m;
    }
  std::vector<OpenRun> open, next;
  for (std::uint32_t i : order) {
    const Projected& q = p[i];
    if (!q.cullable) {
      pieces.push_back({i, false, 0, 0, width, height});
      continue;
    }
    const int bx0 = std::max(0, int(std::floor(q.x - q.outer))),
              bx1 = std::min(width, int(std::ceil(q.x + q.outer))),
              by0 = std::max(0, int(std::floor(q.y - q.outer))),
              by1 = std::min(height, int(std::ceil(q.y + q.outer)));
    if (bx0 >= bx1 || by0 >= by1) continue; // off the image
    const int c0 = bx0 / T, c1 = (bx1 - 1) / T, r0 = by0 / T, r1 = (by1 - 1) / T;
    // Hidden whole when every block it touches is covered nearer than its nearest point.
    bool may_show = false;
    for (int br = r0 / kBlockCells; br <= r1 / kBlockCells && !may_show; ++br)
      for (int bc = c0 / kBlockCells; bc <= c1 / kBlockCells; ++bc)
        if (!(block_cover[std::size_t(br) * block_cols + bc] < q.near_depth - margin)) {
          may_show = true;
          break;
        }
    if (!may_show) continue;

    const std::size_t first_piece = pieces.size();
    auto emit = [&](const OpenRun& run, int y1) {
      pieces.push_back({i, true, std::max(bx0, run.c0 * T), std::max(by0, run.y0),
                        std::min(bx1, (run.c1 + 1) * T), y1});
    };
    open.clear();
    for (int r = r0; r <= r1; ++r) {
      next.clear();
      double* row = covered.data() + std::size_t(r) * cols;
      const double y_lo = r * T - q.y, y_hi = (r + 1) * T - q.y;
      const double near_dy = y_lo > 0 ? y_lo : (y_hi < 0 ? -y_hi : 0.0);
      const double far_dy = std::max(std::abs(y_lo), std::abs(y_hi));
      int run_start = -1;
      for (int c = c0; c <= c1 + 1; ++c) {
        bool shows = false;
        if (c <= c1) {
          const double x_lo = c * T - q.x, x_hi = (c + 1) * T - q.x;
          const double near_dx = x_lo > 0 ? x_lo : (x_hi < 0 ? -x_hi : 0.0);
          const double far_dx = std::max(std::abs(x_lo), std::abs(x_hi));
          double& cell = row[c];
          if (cell >= q.near_depth - margin) { // else hidden here whatever the tile's bounds
            const TileBounds b = bounds(q, std::sqrt(near_dx * near_dx + near_dy * near_dy),
                                        std::sqrt(far_dx * far_dx + far_dy * far_dy), c, r);
            shows = b.touches && !(cell < b.nearest - margin);
            const std::size_t t = std::size_t(r) * cols + c;
            if (shows && !b.covers) { // the silhouette's edge crosses the tile
              std::uint64_t touch = disc_mask(q.x, q.y, b.touch_px, c, r) & whole[t];
              if (mask_depth[t] < b.nearest - margin) touch &= ~mask[t];
              shows = touch != 0;
            }
            if (shows && b.covers && b.farthest + margin < cell) {
              cell = b.farthest + margin;
              block_dirty[std::size_t(r / kBlockCells) * block_cols + c / kBlockCells] = 1;
            } else if (shows && !b.covers) {
              // Pixels it covers join the tile's mask; a farther sphere makes the mask farther.
              const std::uint64_t cover = disc_mask(q.x, q.y, b.cover_px, c, r) & whole[t];
              if (cover && (cover & ~mask[t])) {
                mask[t] |= cover;
                mask_depth[t] =
                    std::max(mask_depth[t] == inf ? -inf : mask_depth[t], b.mask_farthest + margin);
                if (mask[t] == whole[t] && mask_depth[t] < cell) {
                  cell = mask_depth[t];
                  block_dirty[std::size_t(r / kBlockCells) * block_cols + c / kBlockCells] = 1;
                }
              } else if (cover && b.mask_farthest + margin < mask_depth[t] &&
                         (cover | mask[t]) == cover) {
                mask_depth[t] = b.mask_farthest + margin; // covers the whole mask, nearer
              }
            }
          }
        }
        if (shows && run_start < 0) run_start = c;
        if (!shows && run_start >= 0) {
          next.push_back({run_start, c - 1, r * T});
          run_start = -1;
        }
      }
      // A run equal to one of the row above continues that rectangle; the others end.
      for (OpenRun& run : next)
        for (const OpenRun& above : open)
          if (above.c0 == run.c0 && above.c1 == run.c1) run.y0 = above.y0;
      for (const OpenRun& above : open) {
        const bool continues = std::any_of(next.begin(), next.end(), [&](const OpenRun& run) {
          return run.c0 == above.c0 && run.c1 == above.c1;
        });
        if (!continues) emit(above, r * T);
      }
      std::swap(open, next);
    }
    for (const OpenRun& run : open)
      emit(run, std::min(by1, (r1 + 1) * T));
    merge_small_gaps(pieces, first_piece);

    // Blocks whose tiles were covered anew: their largest cover, again.
    for (int br = r0 / kBlockCells; br <= r1 / kBlockCells; ++br)
      for (int bc = c0 / kBlockCells; bc <= c1 / kBlockCells; ++bc) {
        const std::size_t b = std::size_t(br) * block_cols + bc;
        if (!block_dirty[b]) continue;
        block_dirty[b] = 0;
        double largest = 0;
        for (int r = br * kBlockCells; r < std::min(rows, (br + 1) * kBlockCells); ++r)
          for (int c = bc * kBlockCells; c < std::min(cols, (bc + 1) * kBlockCells); ++c)
            largest = std::max(largest, covered[std::size_t(r) * cols + c]);
        block_cover[b] = largest;
      }
  }
}

} // namespace

std::vector<SpherePiece> visible_pieces(const std::vector<SphereInstance>& instances,
                                        const Camera& camera, int width, int height) {
  std::vector<SpherePiece> pieces;
  if (instances.empty() || width < 1 || height < 1) return pieces;
  const Mat4 view = view_matrix(camera);
  const bool perspective = camera.projection == Projection::perspective;
  const double aspect = double(width) / double(height);
  const double half_h = 0.5 * camera.ortho_height, half_w = half_h * aspect;
  const double pixels_per_unit = height / camera.ortho_height; // orthographic
  const double focal = 0.5 * height / std::tan(0.5 * camera.fov_y_degrees * M_PI / 180.0);
  // Off-axis spheres project to ellipses stretched by at most 1/cos²(half the diagonal field).
  const double half_diagonal = std::atan(std::hypot(0.5 * width, 0.5 * height) / focal);
  const double stretch = 1.0 / std::pow(std::cos(half_diagonal), 2);
  // A margin on every depth comparison, well above the depth buffer's resolution, so that
  // rounding on the GPU can never show what the CPU called hidden.
  const double margin = 1e-5 * (camera.far_plane - camera.near_plane);
  // The same for a pixel's distance from a projected centre, in pixels: the GPU computes it in
  // single precision from view-space coordinates as large as the scene, or from angles (~1e-7 of
  // the scene's size, or of the focal length, in pixels), so 10 times that and 0.02 pixels.
  const double scene_pixels =
      perspective ? focal : (camera.far_plane - camera.near_plane) * pixels_per_unit;
  const double slack = 0.02 + 1e-6 * scene_pixels;

  std::vector<Projected> p(instances.size());
  for (std::size_t i = 0; i < instances.size(); ++i) {
    const SphereInstance& s = instances[i];
    const Vec4 v = view * Vec4{s.centre[0], s.centre[1], s.centre[2], 1.0};
    const double depth = -v.z, r = s.radius;
    Projected& q = p[i];
    q.centre_depth = depth, q.radius = r, q.near_depth = depth - r;
    if (!perspective) {
      q.x = (v.x + half_w) * pixels_per_unit, q.y = (v.y + half_h) * pixels_per_unit;
      q.outer = r * pixels_per_unit + 1.5;
      q.cullable = true;
    } else if (depth - r > camera.near_plane) {
      q.x = 0.5 * width + focal * v.x / depth, q.y = 0.5 * height + focal * v.y / depth;
      q.outer = stretch * focal * r / (depth - r) + 1.5;
      q.distance = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
      q.angular_radius = std::asin(std::min(1.0, r / q.distance));
      q.cullable = true;
    }
  }
  std::vector<std::uint32_t> order(instances.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return p[a].near_depth < p[b].near_depth;
  });
  if (perspective) {
    cut_into_pieces(p, order, width, height, margin, PerspectiveBounds(focal, slack, width, height),
                    pieces);
  } else {
    cut_into_pieces(p, order, width, height, margin,
                    OrthographicBounds{1.0 / pixels_per_unit, slack}, pieces);
  }
  std::stable_sort(pieces.begin(), pieces.end(), [](const SpherePiece& a, const SpherePiece& b) {
    return a.instance < b.instance;
  });
  return pieces;
}

std::vector<SphereInstance> cull_hidden(const std::vector<SphereInstance>& instances,
                                        const Camera& camera, int width, int height) {
  std::vector<SphereInstance> out;
  std::uint32_t last = std::numeric_limits<std::uint32_t>::max();
  for (const SpherePiece& piece : visible_pieces(instances, camera, width, height))
    if (piece.instance != last) out.push_back(instances[last = piece.instance]);
  return out;
}

} // namespace perigran::render
