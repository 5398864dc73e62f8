cmake_minimum_required(VERSION 3.16)
project(rigtwin_interfaces)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/SampleBlock.msg"
  "msg/SampleFrame.msg"
  "msg/TestEvent.msg"
  "msg/Criterion.msg"
  "msg/CriteriaReport.msg"
  "msg/ChannelScore.msg"
  "msg/ComparisonReport.msg"
  DEPENDENCIES std_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
