// farsight-bench-stereo-service: the stereo service's whole per-frame path —
// decode the two Image messages, disparity + refinement, clouds, ground
// plane, encode DisparityImage + both PointCloud2s + GroundPlane — on
// simulator frames, next to bare cv::StereoSGBM::compute on the same frames
// (the reference settings of shared/data/README.md), on one core. Prints
// key=value lines per resolution; ratio = service path / bare SGBM.
//
// usage: farsight-bench-stereo-service [--reps N] [--scenario NAME]

#include "common/core/cli11.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "common/convert/image.hpp"
#include "common/runtime/clock.hpp"
#include "services/sim/core/scenario.hpp"
#include "services/sim/core/simulator.hpp"
#include "services/sim/dds/sim_messages.hpp"
#include "services/stereo/core/stereo_head.hpp"
#include "services/stereo/dds/stereo_messages.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace farsight;
  CLI::App app("Stereo service per-frame time vs bare cv::StereoSGBM", "farsight-bench-stereo-service");
  int reps = 10;
  std::string scenario_name = "culdesac";
  app.add_option("--reps", reps, "Frames per resolution")->check(CLI::Range(1, 1000));
  app.add_option("--scenario", scenario_name, "Simulator scenario the frames come from");
  CLI11_PARSE(app, argc, argv);
  cv::setNumThreads(1);

  auto scenario = sim::loadBundledScenario(scenario_name);
  if (!scenario) {
    std::fprintf(stderr, "%s\n", scenario.error().message.c_str());
    return 1;
  }
  for (const auto& [w, h] : {std::pair{320, 240}, std::pair{640, 480}}) {
    sim::SimConfig sim_config;
    sim_config.cameras.width = w;
    sim_config.cameras.height = h;
    auto simulator = sim::Simulator::create(*scenario, sim_config);
    if (!simulator) return 1;
    // A few distinct frames: drive forward between them.
    std::vector<sim::StereoFrame> frames;
    for (int i = 0; i < 4; ++i) {
      frames.push_back(simulator->renderHead(0));
      for (int k = 0; k < 50; ++k) simulator->step(0.01, sim::DriveCommand{1.0, 0.1});
    }
    auto head = stereo::StereoHead::create([] {
      stereo::StereoCoreConfig c;
      c.point_cloud_measured_only = true;  // as farsight-stereo
      return c;
    }());
    if (!head) return 1;

    convert::OutgoingCloud near_cloud, full_cloud;  // reused across frames, as the service does
    std::vector<double> decode_ms, process_ms, encode_ms, total_ms, bare_ms, sgbm_ms, fill_ms, median_ms, cloud_ms, plane_ms;
    std::size_t points = 0;
    for (int r = 0; r < reps; ++r) {
      const sim::StereoFrame& f = frames[static_cast<std::size_t>(r) % frames.size()];
      std::vector<double> d1, d2;
      const std::string frame_id = "optical";
      const msg::CameraInfo li = sim::toCameraInfo(f.camera, false, frame_id, f.stamp_s, d1);
      const msg::CameraInfo ri = sim::toCameraInfo(f.camera, true, frame_id, f.stamp_s, d2);
      auto lm = convert::OutgoingImage::create(f.left, "rgb8", frame_id, runtime::toTime(f.stamp_s));
      auto rm = convert::OutgoingImage::create(f.right, "rgb8", frame_id, runtime::toTime(f.stamp_s));
      const msg::Image& left_msg = lm->message();
      const msg::Image& right_msg = rm->message();

      const auto t0 = Clock::now();
      cv::Mat left_bgr, right_bgr;  // decode: as the service does (view + RGB -> BGR copy)
      cv::cvtColor(*convert::imageView(left_msg), left_bgr, cv::COLOR_RGB2BGR);
      cv::cvtColor(*convert::imageView(right_msg), right_bgr, cv::COLOR_RGB2BGR);
      auto calibration = stereo::calibrationFromCameras(convert::fromCameraInfoMsg(li), convert::fromCameraInfoMsg(ri), 0.8);
      const double t_decode = msSince(t0);
      const auto t1 = Clock::now();
      auto result = head->process(left_bgr, right_bgr, *calibration, f.camera.T_base_camera.cast<float>(), f.stamp_s);
      const double t_process = msSince(t1);
      if (!result) {
        std::fprintf(stderr, "%s\n", result.error().message.c_str());
        return 1;
      }
      const auto t2 = Clock::now();
      const std::string base = "base_link";
      msg::Header header{left_msg.header.stamp, const_cast<char*>(frame_id.c_str())};
      volatile std::size_t sink = 0;
      sink = sink + stereo::toMsg(result->disparity.disparity_px, *calibration, header).image.data._length;
      stereo::toCloud(result->clouds->in_range_base, base, header.stamp, near_cloud);
      stereo::toCloud(result->clouds->full_base, base, header.stamp, full_cloud);
      sink = sink + near_cloud.message().data._length + full_cloud.message().data._length;
      sink = sink + stereo::toMsg(result->ground_plane, stereo::GroundPlaneMethod::kRansacWedge, header).inlier_count;
      const double t_encode = msSince(t2);
      points = result->clouds->in_range_base.size();

      // Bare SGBM, reference settings, on the same (colour) frame.
      const int num_disp = stereo::sgbmNumDisparities(*calibration);
      auto sgbm = cv::StereoSGBM::create(0, num_disp, 5, 8 * 3 * 25, 32 * 3 * 25, 1, 0, 10, 100, 2,
                                         cv::StereoSGBM::MODE_SGBM_3WAY);
      cv::Mat raw;
      const auto t3 = Clock::now();
      sgbm->compute(left_bgr, right_bgr, raw);
      bare_ms.push_back(msSince(t3));

      decode_ms.push_back(t_decode);
      sgbm_ms.push_back(result->disparity.timings.prepare_ms + result->disparity.timings.sgbm_ms);
      fill_ms.push_back(result->disparity.timings.hole_fill_ms);
      median_ms.push_back(result->disparity.timings.median_ms);
      cloud_ms.push_back(result->cloud_ms);
      plane_ms.push_back(result->ground_plane_ms);
      process_ms.push_back(t_process);
      encode_ms.push_back(t_encode);
      total_ms.push_back(t_decode + t_process + t_encode);
    }
    const double total = median(total_ms), bare = median(bare_ms);
    std::printf("size=%dx%d frames=%d decode_ms=%.2f disparity_cloud_plane_ms=%.2f encode_ms=%.2f service_frame_ms=%.2f "
                "service_hz=%.1f bare_sgbm_ms=%.2f ratio_to_bare=%.2f cloud_points=%zu\n",
                w, h, reps, median(decode_ms), median(process_ms), median(encode_ms), total, 1000.0 / total, bare,
                total / bare, points);
    std::printf("size=%dx%d stages sgbm_ms=%.2f hole_fill_ms=%.2f median_ms=%.2f cloud_ms=%.2f plane_ms=%.2f\n", w, h,
                median(sgbm_ms), median(fill_ms), median(median_ms), median(cloud_ms), median(plane_ms));
  }
  return 0;
}
