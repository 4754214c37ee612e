# Fuzz targets (docs/fuzzing.md): one LLVMFuzzerTestOneInput per file. With CBFNAV_FUZZ (clang)
# each is a libFuzzer program; without it each is linked to corpus_runner.cc. Either way CTest
# replays the target's seed corpus and its regressions.
set(fuzz_targets fuzz_mission_config fuzz_campaign_config fuzz_qp_json fuzz_mavlink_decoder)
set(fuzz_libs_fuzz_mission_config cbfnav::sim yaml-cpp)
set(fuzz_libs_fuzz_campaign_config cbfnav::sim yaml-cpp)
set(fuzz_libs_fuzz_qp_json cbfnav_qp_json)
set(fuzz_libs_fuzz_mavlink_decoder cbfnav::mavlink)

# libFuzzer's coverage only in the readers (and what validates their results): instrumenting whole
# libraries would slow every other test of the sanitizer build that shares these objects. Their
# extra option is not the libraries' precompiled header's, which clang then refuses: they parse
# their headers themselves.
if(CBFNAV_FUZZ)
  foreach(source plant/sim_config.cc mission/mission_config.cc
                 campaign/campaign_config.cc campaign/campaign_spec.cc
                 faults/fault_config.cc faults/fault_spec.cc)
    if(EXISTS ${PROJECT_SOURCE_DIR}/sim/src/${source})
      set_source_files_properties(${PROJECT_SOURCE_DIR}/sim/src/${source} TARGET_DIRECTORY cbfnav_sim
                                  PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link SKIP_PRECOMPILE_HEADERS ON)
    endif()
  endforeach()
  set_source_files_properties(${PROJECT_SOURCE_DIR}/config/src/yaml_fields.cc
    TARGET_DIRECTORY cbfnav_config PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link SKIP_PRECOMPILE_HEADERS ON)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/apps/cbfnav_qp/qp_json.cc
    TARGET_DIRECTORY cbfnav_qp_json PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link SKIP_PRECOMPILE_HEADERS ON)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/solvers/src/qp_feasibility.cc
    TARGET_DIRECTORY cbfnav_solvers PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link SKIP_PRECOMPILE_HEADERS ON)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/mavlink/src/codec.cc TARGET_DIRECTORY
                              cbfnav_mavlink PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link SKIP_PRECOMPILE_HEADERS ON)
endif()

foreach(name ${fuzz_targets})
  if(CBFNAV_FUZZ)
    add_executable(${name} ${name}.cc)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set(replay_flags -runs=0)  # run every input once, fuzz nothing
  else()
    add_executable(${name} ${name}.cc corpus_runner.cc)
    set(replay_flags "")
  endif()
  target_link_libraries(${name} PRIVATE ${fuzz_libs_${name}})
  target_compile_definitions(${name} PRIVATE CBFNAV_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs")
  set(folders ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  file(GLOB regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}/*)
  if(regressions)
    list(APPEND folders ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  add_test(NAME ${name}_corpus COMMAND ${name} ${replay_flags} ${folders})
  set_tests_properties(${name}_corpus PROPERTIES LABELS fuzz TIMEOUT 120)
endforeach()
