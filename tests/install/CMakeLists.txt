# es installed into a temporary prefix and run from there with the source and build trees out of
# reach (test_install.sh). Label install, in the default run; it needs the tools built.
add_test(NAME install_relocated
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_relocated PROPERTIES LABELS install TIMEOUT 900 SKIP_RETURN_CODE 77)
