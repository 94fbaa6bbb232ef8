# PCL's EuclideanClusterExtraction as the reference DBSCAN (min_pts = 1) must
# equal: used by tests/detect and bench/.
add_library(uavtrack_testing_pcl pcl_reference.cc)
target_include_directories(uavtrack_testing_pcl PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(uavtrack_testing_pcl
  PUBLIC uavtrack_detect
  PRIVATE ${PCL_SEARCH_LIBRARIES} ${PCL_KDTREE_LIBRARIES} ${PCL_SEGMENTATION_LIBRARIES} uavtrack_warnings)
