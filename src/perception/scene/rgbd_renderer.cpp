#include "perception/scene/rgbd_renderer.hpp"

#include <cmath>
#include <random>

#include "perception/core/parallel_for.hpp"

namespace ius::perception {
namespace {

struct Hit {
  double z = 0.0;  // depth along the optical axis, 0 = miss
  double cos_incidence = 0.0;
  bool table = false;
  Eigen::Vector3d albedo = Eigen::Vector3d::Zero();
};

double tableT(const SceneConfig& c, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const double den = d.dot(c.table_normal);
  if (std::abs(den) < 1e-12) return -1.0;
  return (c.table_point - o).dot(c.table_normal) / den;
}

Hit castRay(const SimScene& scene, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const SceneConfig& c = scene.config();
  Hit hit;
  double t_table = tableT(c, o, d);
  if (t_table <= 0.0) t_table = std::numeric_limits<double>::infinity();
  const RayHit ph = scene.phantom().intersect(o, d, 1e-6, t_table);
  const Eigen::Vector3d dn = d.normalized();
  if (ph.hit()) {
    hit.z = ph.t;
    hit.cos_incidence = std::abs(scene.phantom().normal(ph.triangle).dot(dn));
    hit.albedo = c.phantom_albedo;
  } else if (std::isfinite(t_table)) {
    hit.z = t_table;
    hit.cos_incidence = std::abs(c.table_normal.dot(dn));
    hit.table = true;
    hit.albedo = scene.tableAlbedo(o + d * t_table);
  }
  return hit;
}

}  // namespace

DepthNoiseModel noiseFromBoard(const board::Camera& camera) {
  DepthNoiseModel noise;
  noise.depth_unit_m = camera.depth_unit_m;
  noise.min_range_m = camera.min_range_m;
  noise.max_range_m = camera.max_range_m;
  return noise;
}

RgbdRenderer::RgbdRenderer(const SimScene& scene, CameraIntrinsics intrinsics,
                           DepthNoiseModel noise, RenderOptions options)
    : scene_(scene), intrinsics_(intrinsics), noise_(noise), options_(options) {}

double RgbdRenderer::depthRms(double z) const {
  return z * z * noise_.subpixel_px / (intrinsics_.fx * noise_.baseline_m);
}

RenderedFrame RgbdRenderer::render(const Eigen::Isometry3d& base_T_camera,
                                   std::uint64_t seed) const {
  const int w = intrinsics_.width, h = intrinsics_.height;
  RenderedFrame out;
  out.true_depth = cv::Mat::zeros(h, w, CV_32F);
  cv::Mat cosines = cv::Mat::zeros(h, w, CV_32F);
  cv::Mat shade(h, w, CV_32FC3, cv::Scalar(0, 0, 0));
  const Eigen::Matrix3d R = base_T_camera.linear();
  const Eigen::Vector3d o = base_T_camera.translation();
  const int ss = std::max(1, options_.marker_supersampling);

  parallelFor(h, options_.threads, [&](int row_begin, int row_end) {
    for (int v = row_begin; v < row_end; ++v) {
      for (int u = 0; u < w; ++u) {
        const Eigen::Vector3d d = R * intrinsics_.ray(u, v);
        const Hit hit = castRay(scene_, o, d);
        if (hit.z <= 0.0) continue;
        out.true_depth.at<float>(v, u) = static_cast<float>(hit.z);
        cosines.at<float>(v, u) = static_cast<float>(hit.cos_incidence);
        Eigen::Vector3d albedo = hit.albedo;
        if (hit.table && ss > 1) {
          // Average the texture over sub-pixel samples on the table plane.
          Eigen::Vector3d sum = Eigen::Vector3d::Zero();
          for (int a = 0; a < ss; ++a) {
            for (int b = 0; b < ss; ++b) {
              const Eigen::Vector3d ds =
                  R * intrinsics_.ray(u - 0.5 + (a + 0.5) / ss, v - 0.5 + (b + 0.5) / ss);
              const double t = tableT(scene_.config(), o, ds);
              sum += scene_.tableAlbedo(o + ds * t);
            }
          }
          albedo = sum / double(ss * ss);
        }
        // Headlight Lambert shading plus ambient light.
        const Eigen::Vector3d lit = albedo * (0.3 + 0.7 * hit.cos_incidence);
        shade.at<cv::Vec3f>(v, u) = cv::Vec3f(float(lit[2]), float(lit[1]), float(lit[0]));
      }
    }
  });

  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  out.color.create(h, w, CV_8UC3);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const cv::Vec3f s = shade.at<cv::Vec3f>(v, u);
      cv::Vec3b& c = out.color.at<cv::Vec3b>(v, u);
      for (int k = 0; k < 3; ++k) {
        const double value = 255.0 * s[k] + options_.color_noise_sigma * gauss(rng);
        c[k] = static_cast<unsigned char>(std::clamp(std::lround(value), 0L, 255L));
      }
    }
  }

  out.depth = cv::Mat::zeros(h, w, CV_16U);
  const double cos_grazing = std::cos(noise_.grazing_limit_deg * M_PI / 180.0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const double z = out.true_depth.at<float>(v, u);
      if (z <= 0.0) continue;
      if (!noise_.enabled) {
        out.depth.at<std::uint16_t>(v, u) =
            static_cast<std::uint16_t>(std::min(65535.0, std::round(z / noise_.depth_unit_m)));
        continue;
      }
      const double n = gauss(rng);
      const double r_edge = uniform(rng);
      const double r_drop = uniform(rng);
      if (z < noise_.min_range_m || z > noise_.max_range_m) continue;
      if (cosines.at<float>(v, u) < cos_grazing) continue;
      if (r_drop < noise_.dropout_probability) continue;
      bool edge = false;
      for (int k = 0; k < 4 && !edge; ++k) {
        const int uu = u + (k == 0) - (k == 1), vv = v + (k == 2) - (k == 3);
        if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
        const double zn = out.true_depth.at<float>(vv, uu);
        edge = zn <= 0.0 || std::abs(zn - z) > noise_.edge_jump_m;
      }
      if (edge && r_edge < noise_.edge_hole_probability) continue;
      const double measured = z + depthRms(z) * n;
      out.depth.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(
          std::clamp(std::round(measured / noise_.depth_unit_m), 0.0, 65535.0));
    }
  }
  return out;
}

}  // namespace ius::perception
