#pragma once
// Private to calib/src: OpenCV's predefined ArUco dictionaries by name.
#include <opencv2/aruco/dictionary.hpp>

#include <string>

namespace tangent::calib::detail {

// number of markers in the named dictionary; 0 when the name is unknown
int dictionarySize(const std::string& name);
// the named dictionary; the name must be known (dictionarySize > 0)
cv::Ptr<cv::aruco::Dictionary> dictionary(const std::string& name);

}  // namespace tangent::calib::detail
