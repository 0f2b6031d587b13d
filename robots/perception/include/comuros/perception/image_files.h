// Camera frames as JPEG (for the vision route of the LLM gateway) and PNG
// (debug frames), written with libjpeg-turbo and libpng directly.
// Why not OpenCV's imgcodecs: on Debian it pulls in GDAL and about 120 more
// shared libraries, and loading them was 130 ms of CPU for every simulated
// driver that starts (a team of 100 starts 100 of them on one machine;
// docs/performance.md). Core and imgproc are enough for everything else.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include <opencv2/core.hpp>

#include "comuros/expected.h"

namespace comuros::perception {

// A BGR 8-bit frame (CV_8UC3) as a baseline JPEG of `quality` (1..100).
Expected<std::vector<std::uint8_t>> encode_jpeg(const cv::Mat& bgr, int quality);

// A BGR 8-bit frame (CV_8UC3) as a PNG file at `path` (replaced if it exists).
Status write_png(const std::filesystem::path& path, const cv::Mat& bgr);

}  // namespace comuros::perception
