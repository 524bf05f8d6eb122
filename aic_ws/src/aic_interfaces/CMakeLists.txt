cmake_minimum_required(VERSION 3.8)
project(aic_interfaces)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/MuscleState.msg"
  "msg/MuscleCommand.msg"
  "msg/MuscleStiffness.msg"
  "msg/MuscleTension.msg"
  "msg/MuscleModel.msg"
  "srv/GetMuscleTargets.srv"
  "srv/CheckPublishersMatched.srv"
  DEPENDENCIES std_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
