add_subdirectory(support)
add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(bench)

add_test(NAME lint.no_direct_dds_outside_bus COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lint/no_direct_dds.sh)
set_tests_properties(lint.no_direct_dds_outside_bus PROPERTIES LABELS lint)
add_test(NAME lint.docs_are_user_docs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lint/docs_are_user_docs.sh)
set_tests_properties(lint.docs_are_user_docs PROPERTIES LABELS lint)

add_test(NAME lint.core_dependencies COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lint/core_dependencies.sh)
set_tests_properties(lint.core_dependencies PROPERTIES LABELS lint)
