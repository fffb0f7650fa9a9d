<?xml version="1.0"?>
<!-- rviz with edgeloc's view: global map, mature local map, edges, paths, tf, debug image. -->
<launch>
  <arg name="config" default="$(find edgeloc)/launch/edgeloc.rviz"/>
  <node pkg="rviz" type="rviz" name="edgeloc_rviz" args="-d $(arg config)"/>
</launch>
