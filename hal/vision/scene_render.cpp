#include "hal/vision/scene_render.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/aruco.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace harmoni::hal::vision {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
constexpr double kWhite = 235, kBlack = 25;  // the printed sticker's radiance
constexpr int kTexelsPerCell = 16;
constexpr int kSub = 3;  // sticker pixels are supersampled kSub x kSub

struct Vec3 {
  double x, y, z;
};
Vec3 sub(const double a[3], const double b[3]) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
// Columns of a row-major rotation.
Vec3 col(const double R[9], int c) { return {R[c], R[3 + c], R[6 + c]}; }
// The world direction of camera-frame direction d.
Vec3 to_world(const double R[9], double dx, double dy, double dz) {
  return {R[0] * dx + R[1] * dy + R[2] * dz, R[3] * dx + R[4] * dy + R[5] * dz,
          R[6] * dx + R[7] * dy + R[8] * dz};
}

// Ray-box slab test; entry distance and the axis of the face hit (+1 / -1 per side).
bool ray_box(const double p[3], const Vec3& d, const RenderBox& b, double& t_hit, int& face) {
  const double dd[3] = {d.x, d.y, d.z};
  double t0 = 0.0, t1 = kInf;
  int f = -1;
  for (int k = 0; k < 3; ++k) {
    if (std::fabs(dd[k]) < 1e-12) {
      if (p[k] < b.lo_m[k] || p[k] > b.hi_m[k]) return false;
      continue;
    }
    double a = (b.lo_m[k] - p[k]) / dd[k];
    double c = (b.hi_m[k] - p[k]) / dd[k];
    int fk = dd[k] > 0 ? k : 3 + k;  // entering through lo (k) or hi (3 + k)
    if (a > c) std::swap(a, c);
    if (a > t0) {
      t0 = a;
      f = fk;
    }
    t1 = std::min(t1, c);
    if (t0 > t1) return false;
  }
  if (f < 0) return false;  // the camera inside the box
  t_hit = t0;
  face = f;
  return true;
}

}  // namespace

struct SceneRenderer::Impl {
  int tex_dictionary = -1, tex_id = -1;
  cv::Mat texture;  // the marker with its 1-cell black border, kTexelsPerCell per cell
  cv::Mat radiance, blurred;
  std::vector<double> depth;
  std::vector<float> normal_table;  // unit Gaussian samples for the noise

  const cv::Mat& marker_texture(const MarkerSpec& m) {
    if (m.dictionary != tex_dictionary || m.id != tex_id) {
      const cv::Ptr<cv::aruco::Dictionary> d = cv::aruco::getPredefinedDictionary(m.dictionary);
      cv::aruco::drawMarker(d, m.id, (d->markerSize + 2) * kTexelsPerCell, texture, 1);
      tex_dictionary = m.dictionary;
      tex_id = m.id;
    }
    return texture;
  }
};

SceneRenderer::SceneRenderer(const Intrinsics& cam) : cam_(cam), impl_(std::make_unique<Impl>()) {
  // 64 Ki standard normal samples by Box-Muller from a fixed splitmix sequence: the same on
  // every machine, and a table look-up per pixel instead of a transcendental.
  impl_->normal_table.resize(1u << 16);
  std::uint64_t s = 0x9E3779B97F4A7C15ull;
  auto next = [&s]() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * (1.0 / 9007199254740992.0);
  };
  for (std::size_t i = 0; i < impl_->normal_table.size(); i += 2) {
    const double u1 = std::max(next(), 1e-300), u2 = next();
    const double r = std::sqrt(-2.0 * std::log(u1));
    impl_->normal_table[i] = static_cast<float>(r * std::cos(2 * kPi * u2));
    impl_->normal_table[i + 1] = static_cast<float>(r * std::sin(2 * kPi * u2));
  }
}

SceneRenderer::~SceneRenderer() = default;

bool SceneRenderer::marker_in_view(const RenderScene& sc, const double cam_p[3],
                                   const double cam_R[9]) const {
  const Vec3 n = col(sc.marker_R, 2);
  if (dot(n, sub(cam_p, sc.marker_p_m)) <= 0) return false;  // seen from behind or edge-on
  const Vec3 ax = col(sc.marker_R, 0), ay = col(sc.marker_R, 1);
  const double h = sc.sticker_size_m / 2;
  double umin = kInf, umax = -kInf, vmin = kInf, vmax = -kInf;
  for (int k = 0; k < 4; ++k) {
    const double a = (k == 0 || k == 3) ? -h : h, b = k < 2 ? h : -h;
    const double w[3] = {sc.marker_p_m[0] + a * ax.x + b * ay.x - cam_p[0],
                         sc.marker_p_m[1] + a * ax.y + b * ay.y - cam_p[1],
                         sc.marker_p_m[2] + a * ax.z + b * ay.z - cam_p[2]};
    const Vec3 c = {cam_R[0] * w[0] + cam_R[3] * w[1] + cam_R[6] * w[2],
                    cam_R[1] * w[0] + cam_R[4] * w[1] + cam_R[7] * w[2],
                    cam_R[2] * w[0] + cam_R[5] * w[1] + cam_R[8] * w[2]};
    if (c.z < 0.01) return false;
    umin = std::min(umin, cam_.fx_px * c.x / c.z + cam_.cx_px);
    umax = std::max(umax, cam_.fx_px * c.x / c.z + cam_.cx_px);
    vmin = std::min(vmin, cam_.fy_px * c.y / c.z + cam_.cy_px);
    vmax = std::max(vmax, cam_.fy_px * c.y / c.z + cam_.cy_px);
  }
  return umax >= 0 && vmax >= 0 && umin < cam_.width_px && vmin < cam_.height_px;
}

namespace {

// The pixel rectangle [u0, u1) x [v0, v1) holding the projection of a convex solid given by its
// corners and edges (pairs of corner indices), clipped at the near plane; empty (u0 == u1) when
// it lies wholly behind the camera or outside one side of the view.
void pixel_bounds(const Intrinsics& cam, const double cam_p[3], const double R[9],
                  const double (*pts)[3], int n, const int (*edges)[2], int n_edges, int& u0,
                  int& u1, int& v0, int& v1) {
  constexpr double kNear = 1e-3;
  Vec3 c[8];
  for (int k = 0; k < n; ++k) {
    const double w[3] = {pts[k][0] - cam_p[0], pts[k][1] - cam_p[1], pts[k][2] - cam_p[2]};
    c[k] = {R[0] * w[0] + R[3] * w[1] + R[6] * w[2], R[1] * w[0] + R[4] * w[1] + R[7] * w[2],
            R[2] * w[0] + R[5] * w[1] + R[8] * w[2]};
  }
  double umin = kInf, umax = -kInf, vmin = kInf, vmax = -kInf;
  auto add = [&](const Vec3& q) {
    umin = std::min(umin, cam.fx_px * q.x / q.z + cam.cx_px);
    umax = std::max(umax, cam.fx_px * q.x / q.z + cam.cx_px);
    vmin = std::min(vmin, cam.fy_px * q.y / q.z + cam.cy_px);
    vmax = std::max(vmax, cam.fy_px * q.y / q.z + cam.cy_px);
  };
  for (int k = 0; k < n; ++k) {
    if (c[k].z >= kNear) add(c[k]);
  }
  for (int e = 0; e < n_edges; ++e) {
    const Vec3& a = c[edges[e][0]];
    const Vec3& b = c[edges[e][1]];
    if ((a.z >= kNear) != (b.z >= kNear)) {
      const double t = (kNear - a.z) / (b.z - a.z);
      add({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), kNear});
    }
  }
  u0 = u1 = v0 = v1 = 0;
  if (!(umin <= umax)) return;  // wholly behind
  u0 = static_cast<int>(std::clamp(std::floor(umin) - 1, 0.0, double(cam.width_px)));
  u1 = static_cast<int>(std::clamp(std::ceil(umax) + 2, 0.0, double(cam.width_px)));
  v0 = static_cast<int>(std::clamp(std::floor(vmin) - 1, 0.0, double(cam.height_px)));
  v1 = static_cast<int>(std::clamp(std::ceil(vmax) + 2, 0.0, double(cam.height_px)));
}

// A box's 12 edges over corners indexed by bits (x, y, z); the sticker's 4 over its loop.
constexpr int kBoxEdges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                  {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
constexpr int kQuadEdges[4][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};

}  // namespace

void SceneRenderer::render(const RenderScene& sc, const double cam_p[3], const double R[9],
                           const RenderEffects& fx, std::vector<std::uint8_t>& out) {
  const int W = cam_.width_px, H = cam_.height_px;
  cv::Mat& img = impl_->radiance;
  img.create(H, W, CV_32F);
  std::vector<double>& depth = impl_->depth;
  depth.assign(static_cast<std::size_t>(W) * static_cast<std::size_t>(H), kInf);
  auto ray = [&](double u, double v) {
    return to_world(R, (u - cam_.cx_px) / cam_.fx_px, (v - cam_.cy_px) / cam_.fy_px, 1.0);
  };
  // Floor (z = 0) and background. Only the ray's z matters here; it is linear in u.
  const double dz_du = R[6] / cam_.fx_px;
  for (int v = 0; v < H; ++v) {
    float* row = img.ptr<float>(v);
    double* drow = depth.data() + static_cast<std::size_t>(v) * W;
    const double z0 = ray(0, v).z;
    for (int u = 0; u < W; ++u) {
      const double dz = z0 + dz_du * u;
      if (dz < -1e-9 && cam_p[2] > 0) {
        row[u] = static_cast<float>(sc.floor_grey);
        drow[u] = -cam_p[2] / dz;
      } else {
        row[u] = static_cast<float>(sc.background_grey);
      }
    }
  }
  // Boxes, flat-shaded per face (top brightest).
  static constexpr double kFaceShade[6] = {0.8, 0.65, 0.4, 0.8, 0.65, 1.0};
  for (const RenderBox& b : sc.boxes) {
    double pts[8][3];
    for (int k = 0; k < 8; ++k) {
      pts[k][0] = (k & 1) ? b.hi_m[0] : b.lo_m[0];
      pts[k][1] = (k & 2) ? b.hi_m[1] : b.lo_m[1];
      pts[k][2] = (k & 4) ? b.hi_m[2] : b.lo_m[2];
    }
    int u0, u1, v0, v1;
    pixel_bounds(cam_, cam_p, R, pts, 8, kBoxEdges, 12, u0, u1, v0, v1);
    for (int v = v0; v < v1; ++v) {
      float* row = img.ptr<float>(v);
      for (int u = u0; u < u1; ++u) {
        double t = 0;
        int face = 0;
        const std::size_t i = static_cast<std::size_t>(v) * W + u;
        if (ray_box(cam_p, ray(u, v), b, t, face) && t < depth[i]) {
          depth[i] = t;
          row[u] = static_cast<float>(b.grey * kFaceShade[face]);
        }
      }
    }
  }
  // The sticker: white square, the marker's texture in its middle; supersampled for sub-pixel
  // edges, depth-tested against what is already there (it lies on the object's face).
  const Vec3 n = col(sc.marker_R, 2), ax = col(sc.marker_R, 0), ay = col(sc.marker_R, 1);
  const cv::Mat& tex = impl_->marker_texture(sc.marker);
  const double hs = sc.sticker_size_m / 2, hm = sc.marker.size_m / 2;
  if (dot(n, sub(cam_p, sc.marker_p_m)) > 0 && hs > 0) {
    double pts[4][3];
    for (int k = 0; k < 4; ++k) {
      const double a = (k == 0 || k == 3) ? -hs : hs, c = k < 2 ? hs : -hs;
      pts[k][0] = sc.marker_p_m[0] + a * ax.x + c * ay.x;
      pts[k][1] = sc.marker_p_m[1] + a * ax.y + c * ay.y;
      pts[k][2] = sc.marker_p_m[2] + a * ax.z + c * ay.z;
    }
    int u0, u1, v0, v1;
    pixel_bounds(cam_, cam_p, R, pts, 4, kQuadEdges, 4, u0, u1, v0, v1);
    const Vec3 rel = sub(sc.marker_p_m, cam_p);
    const double plane = dot(n, rel);
    const int T = tex.cols;
    for (int v = v0; v < v1; ++v) {
      float* row = img.ptr<float>(v);
      for (int u = u0; u < u1; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * W + u;
        double sum = 0;
        int hits = 0;
        for (int sv = 0; sv < kSub; ++sv) {
          for (int su = 0; su < kSub; ++su) {
            const Vec3 d = ray(u + (su + 0.5) / kSub - 0.5, v + (sv + 0.5) / kSub - 0.5);
            const double den = dot(n, d);
            if (den >= -1e-12) continue;
            const double t = plane / den;
            if (t <= 0 || t > depth[i] + 2e-3) continue;
            const Vec3 q = {d.x * t - rel.x, d.y * t - rel.y, d.z * t - rel.z};
            const double a = dot(q, ax), c = dot(q, ay);
            if (std::fabs(a) > hs || std::fabs(c) > hs) continue;
            double g = kWhite;
            if (std::fabs(a) <= hm && std::fabs(c) <= hm) {
              const int tc = std::clamp(static_cast<int>((a + hm) / (2 * hm) * T), 0, T - 1);
              const int tr = std::clamp(static_cast<int>((hm - c) / (2 * hm) * T), 0, T - 1);
              g = tex.at<std::uint8_t>(tr, tc) > 127 ? kWhite : kBlack;
            }
            sum += g;
            ++hits;
          }
        }
        if (hits > 0) {
          row[u] = static_cast<float>((sum + (kSub * kSub - hits) * static_cast<double>(row[u])) /
                                      (kSub * kSub));
        }
      }
    }
  }
  // Optics, motion, exposure, noise.
  cv::Mat* src = &img;
  if (fx.blur_sigma_px > 0) {
    cv::GaussianBlur(*src, impl_->blurred, cv::Size(0, 0), fx.blur_sigma_px, fx.blur_sigma_px,
                     cv::BORDER_REPLICATE);
    src = &impl_->blurred;
  }
  if (fx.motion_blur_px > 1) {
    const int k = 2 * static_cast<int>(std::ceil(fx.motion_blur_px / 2)) + 1;
    cv::Mat kernel = cv::Mat::zeros(k, k, CV_32F);
    const double c = (k - 1) / 2.0, r = fx.motion_blur_px / 2;
    const int steps = 4 * k;
    for (int s = 0; s <= steps; ++s) {
      const double l = -r + 2 * r * s / steps;
      const int x = static_cast<int>(std::lround(c + l * std::cos(fx.motion_angle_rad)));
      const int y = static_cast<int>(std::lround(c + l * std::sin(fx.motion_angle_rad)));
      kernel.at<float>(std::clamp(y, 0, k - 1), std::clamp(x, 0, k - 1)) += 1.0f;
    }
    kernel /= cv::sum(kernel)[0];
    cv::Mat smeared;
    cv::filter2D(*src, smeared, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
    impl_->blurred = smeared;
    src = &impl_->blurred;
  }
  out.resize(static_cast<std::size_t>(W) * static_cast<std::size_t>(H));
  std::uint64_t s = fx.seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull;
  const float* table = impl_->normal_table.data();
  const float gain = static_cast<float>(fx.exposure), sigma = static_cast<float>(fx.noise_sigma);
  for (int v = 0; v < H; ++v) {
    const float* row = src->ptr<float>(v);
    std::uint8_t* o = out.data() + static_cast<std::size_t>(v) * W;
    for (int u = 0; u < W; ++u) {
      float g = row[u] * gain;
      if (sigma > 0) {
        s ^= s << 13;  // xorshift64
        s ^= s >> 7;
        s ^= s << 17;
        g += sigma * table[s & 0xFFFF];
      }
      o[u] = static_cast<std::uint8_t>(std::clamp(g, 0.0f, 255.0f) + 0.5f);
    }
  }
}

}  // namespace harmoni::hal::vision
