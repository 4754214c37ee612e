#include "cbfnav/core/control/vehicle_state.h"

namespace cbfnav::core {

InertialState ExpressIn(const InertialState& state_i, const Eigen::Quaterniond& q_j_i) {
  InertialState state_j = state_i;
  state_j.v_i = q_j_i * state_i.v_i;
  state_j.q_i_D = (q_j_i * state_i.q_i_D).normalized();
  return state_j;
}

}  // namespace cbfnav::core
