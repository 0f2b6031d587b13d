#include "comuros/perception/image_files.h"

#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <jpeglib.h>
#include <png.h>

namespace comuros::perception {

namespace {

Status check_frame(const cv::Mat& bgr) {
  if (bgr.empty()) return make_error(ErrorCode::kInvalidArgument, "the frame is empty");
  if (bgr.type() != CV_8UC3) {
    return make_error(ErrorCode::kInvalidArgument,
                      "the frame is not 8-bit BGR (OpenCV type " + std::to_string(bgr.type()) + ", expected CV_8UC3)");
  }
  return {};
}

// libjpeg reports errors by calling error_exit, which must not return: it
// jumps back to compress(). Only trivially destructible objects live between
// the setjmp and the jump.
struct JpegErrors {
  jpeg_error_mgr manager;
  std::jmp_buf back;
  char message[JMSG_LENGTH_MAX];
};

void jpeg_error_exit(j_common_ptr info) {
  auto* errors = reinterpret_cast<JpegErrors*>(info->err);
  (*info->err->format_message)(info, errors->message);
  std::longjmp(errors->back, 1);
}

// Returns false with `errors.message` set; `out` is malloc'ed by libjpeg (free it).
bool compress(const cv::Mat& bgr, int quality, JpegErrors& errors, unsigned char** out, unsigned long* size) {
  jpeg_compress_struct info;
  info.err = jpeg_std_error(&errors.manager);
  errors.manager.error_exit = jpeg_error_exit;
  if (setjmp(errors.back) != 0) {
    jpeg_destroy_compress(&info);
    return false;
  }
  jpeg_create_compress(&info);
  jpeg_mem_dest(&info, out, size);
  info.image_width = static_cast<JDIMENSION>(bgr.cols);
  info.image_height = static_cast<JDIMENSION>(bgr.rows);
  info.input_components = 3;
  info.in_color_space = JCS_EXT_BGR;  // libjpeg-turbo: OpenCV's channel order as it is
  jpeg_set_defaults(&info);
  jpeg_set_quality(&info, quality, TRUE);
  jpeg_start_compress(&info, TRUE);
  while (info.next_scanline < info.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(bgr.ptr<unsigned char>(static_cast<int>(info.next_scanline)));
    jpeg_write_scanlines(&info, &row, 1);
  }
  jpeg_finish_compress(&info);
  jpeg_destroy_compress(&info);
  return true;
}

}  // namespace

Expected<std::vector<std::uint8_t>> encode_jpeg(const cv::Mat& bgr, int quality) {
  if (Status ok = check_frame(bgr); !ok) return ok.error();
  if (quality < 1 || quality > 100) {
    return make_error(ErrorCode::kInvalidArgument, "JPEG quality " + std::to_string(quality) + " is not within 1..100");
  }
  JpegErrors errors{};
  unsigned char* out = nullptr;
  unsigned long size = 0;
  const bool ok = compress(bgr, quality, errors, &out, &size);
  std::vector<std::uint8_t> jpeg;
  if (ok && out != nullptr) jpeg.assign(out, out + size);
  std::free(out);
  if (!ok) return make_error(ErrorCode::kFailed, std::string("could not encode the frame as JPEG: ") + errors.message);
  return jpeg;
}

Status write_png(const std::filesystem::path& path, const cv::Mat& bgr) {
  if (Status ok = check_frame(bgr); !ok) return make_error(ok.error().code, path.string() + ": " + ok.error().message);
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(bgr.cols);
  image.height = static_cast<png_uint_32>(bgr.rows);
  image.format = PNG_FORMAT_BGR;
  const auto stride = static_cast<png_int_32>(bgr.step[0]);
  const int written = png_image_write_to_file(&image, path.c_str(), 0, bgr.data, stride, nullptr);
  const std::string why = image.message;
  png_image_free(&image);
  if (written == 0) return make_error(ErrorCode::kFailed, "cannot write frame " + path.string() + ": " + why);
  return {};
}

}  // namespace comuros::perception
