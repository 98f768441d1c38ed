#pragma once
// Calibration boards seen by a pinhole camera of known intrinsics, for the calibration tests:
// the board's own picture (OpenCV's CharucoBoard::draw) warped into the camera by the homography
// K [r1 r2 t], rendered `ss` times larger and averaged down so edges are anti-aliased.
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace harmoni::hal::vision::testing {

// A ChArUco board inside a white margin of one square, in front of a grey background. The
// board frame's origin is its first inner corner (one square in from the top-left of the
// squares, as the chessboard tests place theirs), x along the rows, y down the columns, z into
// the board; (rvec, tvec) map it into the camera. K is the camera matrix of the output image
// (pixel centres at integer coordinates, OpenCV's convention).
inline cv::Mat charuco_view(const cv::Ptr<cv::aruco::CharucoBoard>& board, const cv::Matx33d& K,
                            cv::Size size, const cv::Vec3d& rvec, const cv::Vec3d& tvec, int ss = 4,
                            int px_per_square = 80) {
  const cv::Size squares = board->getChessboardSize();
  const double s = board->getSquareLength();
  cv::Mat picture;
  board->draw(cv::Size(squares.width * px_per_square, squares.height * px_per_square), picture, 0,
              1);
  cv::copyMakeBorder(picture, picture, px_per_square, px_per_square, px_per_square, px_per_square,
                     cv::BORDER_CONSTANT, cv::Scalar(255));
  // Picture pixel (u, v) -> board metres: its centre is (u + 0.5, v + 0.5) pixels from the
  // picture's corner, which is two squares (margin and first square) up and left of the origin.
  const double k = s / px_per_square, off = 0.5 * k - 2 * s;
  const cv::Matx33d A(k, 0, off, 0, k, off, 0, 0, 1);
  cv::Matx33d R;
  cv::Rodrigues(rvec, R);
  const cv::Matx33d Rt(R(0, 0), R(0, 1), tvec[0], R(1, 0), R(1, 1), tvec[1], R(2, 0), R(2, 1),
                       tvec[2]);
  // The larger image's pixel centres: output pixel x covers big pixels x*ss .. x*ss + ss - 1.
  const double c = (ss - 1) / 2.0;
  const cv::Matx33d S(ss, 0, c, 0, ss, c, 0, 0, 1);
  const cv::Matx33d H = S * K * Rt * A;
  cv::Mat big;
  cv::warpPerspective(picture, big, cv::Mat(H), cv::Size(size.width * ss, size.height * ss),
                      cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(150));
  cv::Mat out;
  cv::resize(big, out, size, 0, 0, cv::INTER_AREA);
  return out;
}

}  // namespace harmoni::hal::vision::testing
