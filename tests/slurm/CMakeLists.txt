# A one-node Slurm on this machine (issue 15): the campaign as an array job and its merge must
# reproduce the single-process campaign. Release only: under the sanitizers it would test the
# same scripts again, slower.
if(NOT CBFNAV_SANITIZE)
  add_test(NAME slurm_campaign
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_campaign_test.sh $<TARGET_FILE:cbfnav>
            ${PROJECT_SOURCE_DIR})
  set_tests_properties(slurm_campaign PROPERTIES LABELS slurm TIMEOUT 300)
endif()
