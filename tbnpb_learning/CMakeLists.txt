cmake_minimum_required(VERSION 3.10)
project(tbnpb_learning)

find_package(catkin REQUIRED COMPONENTS tbnpb_msgs)
catkin_package(CATKIN_DEPENDS tbnpb_msgs)
