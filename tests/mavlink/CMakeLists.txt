# Tests of cbfnav_mavlink: the codec, PX4's conventions, the links, and the wire format checked
# against node-mavlink (an independent implementation, installed by scripts/setup.sh).
cbfnav_add_test(mavlink_codec_test SOURCES codec_test.cc LIBS cbfnav::mavlink LABELS mavlink)
cbfnav_add_test(mavlink_px4_test SOURCES px4_test.cc LIBS cbfnav::mavlink LABELS mavlink)
cbfnav_add_test(mavlink_link_test SOURCES link_test.cc LIBS cbfnav::mavlink util LABELS mavlink)
cbfnav_add_test(mavlink_node_interop_test SOURCES node_interop_test.cc
  LIBS cbfnav::mavlink nlohmann_json::nlohmann_json LABELS mavlink)
target_compile_definitions(mavlink_node_interop_test PRIVATE
  CBFNAV_NODE_PEER="${CMAKE_CURRENT_SOURCE_DIR}/node/mavlink_peer.js")
