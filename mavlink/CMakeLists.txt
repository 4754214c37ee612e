# The MAVLink boundary: a v2 codec for the messages cbfnav speaks (bytes <-> plain structs), UDP
# and serial links, and PX4's conventions with every frame and thrust conversion at the edge.
# The codec knows nothing of missions; core's onboard step knows nothing of MAVLink.
cbfnav_add_library(mavlink
  SOURCES src/codec.cc src/link.cc src/px4.cc
  PUBLIC_LIBS Eigen3::Eigen)
