poegrasp_add_test(test_math SOURCES test_pose.cpp test_kernels.cpp test_parallel.cpp test_statistics.cpp)
