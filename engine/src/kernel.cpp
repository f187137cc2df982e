#include "sphbim/kernel.hpp"

namespace sphbim {

Kernel make_kernel(KernelType type, Scalar R, int dimension) {
  switch (type) {
    case KernelType::wendland_c2:
      return WendlandC2(R, dimension);
    case KernelType::wendland_c4:
      return WendlandC4(R, dimension);
    case KernelType::wendland_c6:
      return WendlandC6(R, dimension);
  }
  throw InvalidScene("kernel.type", "unknown kernel");
}

const char* to_string(KernelType type) {
  switch (type) {
    case KernelType::wendland_c2:
      return "wendland_c2";
    case KernelType::wendland_c4:
      return "wendland_c4";
    case KernelType::wendland_c6:
      return "wendland_c6";
  }
  return "unknown";
}

}  // namespace sphbim
