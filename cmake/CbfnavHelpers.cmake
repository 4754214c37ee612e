include(GNUInstallDirs)

# cbfnav_add_library(<module> SOURCES ... [PUBLIC_LIBS ...] [PRIVATE_LIBS ...])
#   One library target per module folder: cbfnav_<module>, aliased cbfnav::<module> (the name
#   find_package(cbfnav) gives it too), public headers under <module>/include/cbfnav/<module>/,
#   installed with its headers into the cbfnavTargets export (cmake/CbfnavInstall.cmake).
function(cbfnav_add_library module)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  add_library(cbfnav_${module} ${ARG_SOURCES})
  add_library(cbfnav::${module} ALIAS cbfnav_${module})
  set_target_properties(cbfnav_${module} PROPERTIES EXPORT_NAME ${module})
  target_include_directories(cbfnav_${module} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(cbfnav_${module} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
  install(TARGETS cbfnav_${module} EXPORT cbfnavTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# cbfnav_install_app(<target>): a command-line program, installed into bin/.
function(cbfnav_install_app target)
  install(TARGETS ${target} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# cbfnav_add_test(<name> SOURCES ... LIBS ... [LABELS ...])
#   A GoogleTest executable registered with CTest test by test.
function(cbfnav_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  set(properties TIMEOUT ${ARG_TIMEOUT})
  if(ARG_LABELS)
    list(APPEND properties LABELS "${ARG_LABELS}")
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES ${properties}
    DISCOVERY_TIMEOUT 60)
endfunction()

# cbfnav_add_benchmark(<name> SOURCES ... LIBS ... [SMOKE_ARGS ...])
#   A Google Benchmark program, also registered with CTest at its smallest size
#   (SMOKE_ARGS, e.g. a --benchmark_filter) so that it cannot rot.
function(cbfnav_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;SMOKE_ARGS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
  if(CBFNAV_BUILD_TESTS)
    add_test(NAME ${name}_smoke COMMAND ${name} --benchmark_min_time=0.001 ${ARG_SMOKE_ARGS}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(${name}_smoke PROPERTIES LABELS bench TIMEOUT 300)
  endif()
endfunction()

include(GoogleTest OPTIONAL)
