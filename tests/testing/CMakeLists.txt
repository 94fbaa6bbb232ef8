# PCL's EuclideanClusterExtraction as the reference DBSCAN (min_pts = 1) must
# equal: used by tests/detect and bench/.
add_library(uavtrack_testing_pcl pcl_reference.cc)
target_include_directories(uavtrack_testing_pcl PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(uavtrack_testing_pcl
  PUBLIC uavtrack_detect
  PRIVATE ${PCL_SEARCH_LIBRARIES} ${PCL_KDTREE_LIBRARIES} ${PCL_SEGMENTATION_LIBRARIES} uavtrack_warnings)

# Helpers of the server's tests: a child process read line by line, and a
# throwaway CA with server and client certificates made with OpenSSL (a
# dependency of Debian's libgrpc-dev).
find_package(OpenSSL REQUIRED)
add_library(uavtrack_testing_server child_process.cc test_certificates.cc)
target_include_directories(uavtrack_testing_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(uavtrack_testing_server PRIVATE OpenSSL::Crypto uavtrack_warnings)
