# Test plugins land in POEGRASP_TEST_PLUGIN_DIR, which the host never searches by default.
poegrasp_add_plugin(testplug_good TEST SOURCES plugins/good_a.cpp plugins/good_b.cpp)
poegrasp_add_plugin(testplug_throwing TEST SOURCES plugins/throwing.cpp)
poegrasp_add_plugin(testplug_bad_abi TEST SOURCES plugins/bad_abi.cpp)
target_compile_definitions(testplug_bad_abi PRIVATE POEGRASP_ABI_STAMP_TEST_API_VERSION=999)

poegrasp_add_test(test_plugin_host SOURCES test_plugin_host.cpp LIBS GTest::gmock ${CMAKE_DL_LIBS})
add_dependencies(test_plugin_host testplug_good testplug_throwing testplug_bad_abi)
