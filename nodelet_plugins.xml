<library path="lib/libedgeloc_nodelets">
  <class name="edgeloc/EdgeStereo" type="edgeloc::EdgeStereoNodelet" base_class_type="nodelet::Nodelet">
    <description>Manhattan edges, vanishing-point heading and stereo vertical edges of a rectified
      stereo pair: publishes the heading observation, the local edge map, a debug image and markers.</description>
  </class>
  <class name="edgeloc/MapFusion" type="edgeloc::MapFusionNodelet" base_class_type="nodelet::Nodelet">
    <description>Fuses the last local edge maps with odometry into the mature local map.</description>
  </class>
  <class name="edgeloc/Localization" type="edgeloc::LocalizationNodelet" base_class_type="nodelet::Nodelet">
    <description>Registers mature local maps on the global map, global localization, and the
      retroactive map -> odom correction on tf.</description>
  </class>
  <class name="edgeloc/Mapping" type="edgeloc::MappingNodelet" base_class_type="nodelet::Nodelet">
    <description>Mapping run (issue 16): learns the building's vertical edges and the robot's path
      from the local edge maps, headings and odometry, given the plan's walls and a known start;
      publishes the keyframe path, the learned edges and map -> odom; ~save_map writes map.yaml.</description>
  </class>
</library>
