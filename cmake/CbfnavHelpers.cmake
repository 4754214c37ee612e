include(GNUInstallDirs)

# cbfnav_add_library(<module> [HEADER_ONLY] SOURCES ... [PUBLIC_LIBS ...] [PRIVATE_LIBS ...])
#   One library target per module folder: cbfnav_<module>, aliased cbfnav::<module> (the name
#   find_package(cbfnav) gives it too), public headers under <module>/include/cbfnav/<module>/,
#   installed with its headers into the cbfnavTargets export (cmake/CbfnavInstall.cmake).
#   HEADER_ONLY makes it an INTERFACE library (no sources, no PRIVATE_LIBS).
function(cbfnav_add_library module)
  cmake_parse_arguments(ARG "HEADER_ONLY" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  if(ARG_HEADER_ONLY)
    add_library(cbfnav_${module} INTERFACE)
    set(scope INTERFACE)
  else()
    add_library(cbfnav_${module} ${ARG_SOURCES})
    set(scope PUBLIC)
  endif()
  add_library(cbfnav::${module} ALIAS cbfnav_${module})
  set_target_properties(cbfnav_${module} PROPERTIES EXPORT_NAME ${module})
  target_include_directories(cbfnav_${module} ${scope}
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(cbfnav_${module} ${scope} ${ARG_PUBLIC_LIBS})
  if(ARG_PRIVATE_LIBS)
    target_link_libraries(cbfnav_${module} PRIVATE ${ARG_PRIVATE_LIBS})
  endif()
  if(NOT ARG_HEADER_ONLY)
    cbfnav_use_library_pch(cbfnav_${module})
  endif()
  install(TARGETS cbfnav_${module} EXPORT cbfnavTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# cbfnav_add_library_pch()
#   Parsing Eigen and the standard library is 1.5-3 s of each library source's compile (GCC -O3
#   and clang -O1 alike, measured), so the libraries share one precompiled header,
#   cmake/pch/library_pch.h, compiled once by the target cbfnav_library_pch with the libraries'
#   flags (position-independent, the build type's and the sanitizers'). The code compiled is the
#   same with it and without (the object files' disassembly compared). Call it before any library.
function(cbfnav_add_library_pch)
  add_library(cbfnav_library_pch STATIC ${PROJECT_SOURCE_DIR}/cmake/pch/library_pch.cc)
  target_link_libraries(cbfnav_library_pch PRIVATE Eigen3::Eigen)
  target_precompile_headers(cbfnav_library_pch PRIVATE ${PROJECT_SOURCE_DIR}/cmake/pch/library_pch.h)
endfunction()

# cbfnav_use_library_pch(<target>): a static library of this project reuses the libraries'
#   precompiled header (executables compile position-independent executables' code, which the
#   header's -fPIC build does not serve).
function(cbfnav_use_library_pch target)
  target_precompile_headers(${target} REUSE_FROM cbfnav_library_pch)
endfunction()

# cbfnav_check_link_closure(<target> FORBIDDEN <regex>)
#   Fails the configuration when anything <target> links, directly or through the link interfaces
#   of what it links (a static library's private dependencies included), matches <regex> (lower
#   case): a module boundary that the build keeps. Call it once every target is defined.
function(cbfnav_check_link_closure target)
  cmake_parse_arguments(ARG "" "FORBIDDEN" "" ${ARGN})
  set(seen "")
  set(queue ${target})
  while(queue)
    list(POP_FRONT queue item)
    # $<LINK_ONLY:x> is still linked; other generator expressions and directory markers are not
    # names of libraries.
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" item "${item}")
    if(item MATCHES "^\\$<|^::@" OR item IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${item})
    string(TOLOWER "${item}" lower)
    if(lower MATCHES "${ARG_FORBIDDEN}")
      message(FATAL_ERROR "${target} links ${item} (forbidden: ${ARG_FORBIDDEN}); what it links: ${seen}")
    endif()
    if(NOT TARGET ${item})
      continue()
    endif()
    get_target_property(aliased ${item} ALIASED_TARGET)
    if(aliased)
      list(APPEND queue ${aliased})
      continue()
    endif()
    get_target_property(type ${item} TYPE)
    set(properties INTERFACE_LINK_LIBRARIES)
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      list(APPEND properties LINK_LIBRARIES)
    endif()
    foreach(property ${properties})
      get_target_property(libs ${item} ${property})
      if(libs)
        list(APPEND queue ${libs})
      endif()
    endforeach()
  endwhile()
endfunction()

# cbfnav_install_app(<target>): a command-line program, installed into bin/.
function(cbfnav_install_app target)
  install(TARGETS ${target} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# cbfnav_use_test_pch(<target>)
#   Compiling a test is mostly parsing GoogleTest, Eigen and the standard library, and the test code
#   itself needs no optimization (the libraries under test keep the build type's): in a Release
#   build the tests compile at -O1, and every test reuses the one precompiled header of
#   tests/test_pch.h (target cbfnav_test_pch, which compiles with the same flags).
function(cbfnav_use_test_pch target)
  if(CMAKE_BUILD_TYPE STREQUAL "Release")
    # GCC 12 at -O1 warns falsely on libstdc++'s inlined std::string concatenation (a memcpy
    # in char_traits.h out of bounds, which cannot happen); -O3 does not inline it there.
    target_compile_options(${target} PRIVATE -O1
      $<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds -Wno-stringop-overflow>)
  endif()
  if(TARGET cbfnav_test_pch AND NOT target STREQUAL "cbfnav_test_pch")
    target_precompile_headers(${target} REUSE_FROM cbfnav_test_pch)
  endif()
endfunction()

# cbfnav_add_test(<name> SOURCES ... LIBS ... [LABELS ...])
#   A GoogleTest executable registered with CTest test by test.
function(cbfnav_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  cbfnav_use_test_pch(${name})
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
