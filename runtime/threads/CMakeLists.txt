# The static thread pool the generated graph splits its layers over (threads made at init, none
# per frame).
find_package(Threads REQUIRED)
add_library(xfeat_threads STATIC thread_pool.cc)
target_include_directories(xfeat_threads PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(xfeat_threads PUBLIC Threads::Threads)
