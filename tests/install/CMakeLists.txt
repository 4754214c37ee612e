# cmake --install, a consumer project built against the installed package, and the installed
# app run from another folder (issue 11). Not in the sanitizer build: the consumer would link
# instrumented libraries without the sanitizers' runtime.
if(CBFNAV_SANITIZE)
  return()
endif()
add_test(NAME install_consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_consumer PROPERTIES LABELS apps TIMEOUT 600
  PASS_REGULAR_EXPRESSION "consumer: all checks passed.*install_test: the installed cbfnav flew")
