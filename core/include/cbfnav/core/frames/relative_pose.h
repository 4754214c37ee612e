#pragma once

// The frames' types live in their own small target, cbfnav::frames; core names them as its own.
#include "cbfnav/frames/relative_pose.h"

namespace cbfnav::core {

using frames::FramePose;
using frames::RelativePoseMeasurement;

}  // namespace cbfnav::core
