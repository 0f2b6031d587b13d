// JPEG and PNG frames without OpenCV's imgcodecs: decoded back by OpenCV, the
// pixels and their channel order are what was encoded.
#include <gtest/gtest.h>

#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "comuros/perception/image_files.h"

namespace comuros::perception {
namespace {

namespace fs = std::filesystem;

// Left half blue, right half red (BGR): a swapped channel order shows at once.
cv::Mat two_colours() {
  cv::Mat frame(48, 64, CV_8UC3, cv::Scalar(200, 30, 10));
  cv::rectangle(frame, cv::Rect(32, 0, 32, 48), cv::Scalar(10, 30, 200), cv::FILLED);
  return frame;
}

TEST(ImageFiles, AJpegDecodesToTheFrameWithItsChannelOrder) {
  const cv::Mat frame = two_colours();
  auto jpeg = encode_jpeg(frame, 85);
  ASSERT_TRUE(jpeg) << jpeg.error().message;
  ASSERT_GT(jpeg->size(), 4u);
  EXPECT_EQ((*jpeg)[0], 0xFF);  // SOI marker
  EXPECT_EQ((*jpeg)[1], 0xD8);
  const cv::Mat back = cv::imdecode(*jpeg, cv::IMREAD_COLOR);
  ASSERT_EQ(back.size(), frame.size());
  // Lossy, but close away from the colour edge.
  const cv::Vec3b left = back.at<cv::Vec3b>(24, 8), right = back.at<cv::Vec3b>(24, 56);
  EXPECT_NEAR(left[0], 200, 12);
  EXPECT_NEAR(left[2], 10, 12);
  EXPECT_NEAR(right[0], 10, 12);
  EXPECT_NEAR(right[2], 200, 12);
}

TEST(ImageFiles, LowerQualityIsSmaller) {
  cv::Mat noise(120, 160, CV_8UC3);
  cv::randu(noise, cv::Scalar::all(0), cv::Scalar::all(255));
  auto fine = encode_jpeg(noise, 95);
  auto coarse = encode_jpeg(noise, 20);
  ASSERT_TRUE(fine && coarse);
  EXPECT_LT(coarse->size(), fine->size());
}

TEST(ImageFiles, AFrameItCannotEncodeIsAClearError) {
  auto empty = encode_jpeg(cv::Mat(), 85);
  ASSERT_FALSE(empty);
  EXPECT_NE(empty.error().message.find("empty"), std::string::npos) << empty.error().message;
  auto grey = encode_jpeg(cv::Mat(8, 8, CV_8UC1, cv::Scalar(3)), 85);
  ASSERT_FALSE(grey);
  EXPECT_NE(grey.error().message.find("CV_8UC3"), std::string::npos) << grey.error().message;
  auto quality = encode_jpeg(two_colours(), 0);
  ASSERT_FALSE(quality);
  EXPECT_NE(quality.error().message.find("1..100"), std::string::npos) << quality.error().message;
}

TEST(ImageFiles, APngIsLosslessAndKeepsTheChannelOrder) {
  const fs::path file = fs::temp_directory_path() / ("comuros-png-" + std::to_string(::getpid()) + ".png");
  const cv::Mat frame = two_colours();
  ASSERT_TRUE(write_png(file, frame));
  const cv::Mat back = cv::imread(file.string(), cv::IMREAD_COLOR);
  ASSERT_EQ(back.size(), frame.size());
  EXPECT_EQ(cv::norm(back, frame, cv::NORM_INF), 0.0);
  // A region of a larger frame (its rows are not contiguous) is written as itself.
  cv::Mat big(100, 100, CV_8UC3, cv::Scalar(1, 2, 3));
  frame.copyTo(big(cv::Rect(10, 20, 64, 48)));
  ASSERT_TRUE(write_png(file, big(cv::Rect(10, 20, 64, 48))));
  EXPECT_EQ(cv::norm(cv::imread(file.string(), cv::IMREAD_COLOR), frame, cv::NORM_INF), 0.0);
  fs::remove(file);
}

TEST(ImageFiles, APngWhereNoFileCanBeIsAClearError) {
  const fs::path file = fs::temp_directory_path() / ("comuros-no-dir-" + std::to_string(::getpid())) / "x.png";
  Status written = write_png(file, two_colours());
  ASSERT_FALSE(written);
  EXPECT_NE(written.error().message.find(file.string()), std::string::npos) << written.error().message;
}

}  // namespace
}  // namespace comuros::perception
