include(GoogleTest)
find_package(GTest REQUIRED)
# One subdirectory per module; each declares its tests with rftaxis_test().
set(RFTAXIS_TEST_MODULES "" CACHE STRING "Modules whose tests are built (empty: all)")
set(_test_modules ${RFTAXIS_TEST_MODULES})
if(NOT _test_modules)
  set(_test_modules core world radio io calibrate plot robot optim locate seek experiment apps python)
endif()
foreach(m IN LISTS _test_modules)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/CMakeLists.txt)
    add_subdirectory(${m})
  endif()
endforeach()

# The installed package works for an out-of-tree consumer (find_package(rftaxis)).
add_test(NAME install.consumer_builds_against_installed_package
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/cmake_export_test -DSANITIZE=${RFTAXIS_SANITIZE} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake_export/run.cmake)
set_tests_properties(install.consumer_builds_against_installed_package PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
