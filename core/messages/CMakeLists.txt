add_library(cuvtrack_messages message.cpp wire.cpp state_digest.cpp)
target_include_directories(cuvtrack_messages PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(cuvtrack_messages PUBLIC Eigen3::Eigen PRIVATE cuvtrack_warnings)

cuvtrack_add_test(messages_test unit test/message_test.cpp test/payload_test.cpp test/wire_test.cpp test/state_digest_test.cpp)
target_link_libraries(messages_test PRIVATE cuvtrack_messages)
