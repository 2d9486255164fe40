// A downstream program using the installed package.
#include <tangent/calib.hpp>
#include <tangent/constraints.hpp>
#include <tangent/perception.hpp>
#include <tangent/robot_tools.hpp>

#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const auto set = tangent::constraints::readConstraintSet(argv[1]);
  if (!set) {
    std::cerr << set.message() << '\n';
    return 1;
  }
  tangent::calib::CameraModel cam;
  cam.width = 640;
  cam.height = 480;
  std::cout << "boxes: " << set->boxes.size() << " camera ok: " << cam.check().empty() << '\n';
  return 0;
}
