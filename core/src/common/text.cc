#include "cbfnav/core/common/text.h"

namespace cbfnav::core {

std::string FormatVector(const Eigen::Ref<const Eigen::VectorXd>& v) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i > 0) out += ", ";
    out += FormatNumber(v[i]);
  }
  return out + "]";
}

}  // namespace cbfnav::core
