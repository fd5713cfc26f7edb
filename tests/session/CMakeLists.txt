# SPDX-License-Identifier: MIT
# Tests of the session file (session.h): exact round trips, versions, relative sources, errors.
formwork_add_gtest(session_test SOURCES session_test.cc ${PROJECT_SOURCE_DIR}/tests/engine/test_files.cc)
target_include_directories(session_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/engine)
